#include "plumbline/metric/keyframe_place.hpp"

#include <cstdio>
#include <map>
#include <set>

#include "plumbline/slam/map_parts.hpp"

namespace plumbline {
namespace {

// The excluded keyframes reachable from `start` through map points that only excluded keyframes
// observe: a point shared with a kept keyframe is one of the wrong matches that glued the
// component, and does not link.
std::vector<std::size_t> ExcludedGroup(const ProjectData& p, std::size_t start) {
  const std::size_t n = p.map.keyframes.size();
  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t k = 0; k < n; ++k) index_of[p.map.keyframes[k].id] = k;
  std::vector<bool> excluded(n, false);
  for (std::size_t k = 0; k < n; ++k) excluded[k] = p.keyframe_checks[k].state == "excluded";
  std::vector<bool> in(n, false);
  in[start] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (const MapPoint& point : p.map.points) {
      bool touches = false, only_excluded = true;
      for (const Observation& ob : point.observations) {
        const auto it = index_of.find(ob.keyframe_id);
        if (it == index_of.end()) continue;
        touches |= in[it->second];
        only_excluded &= excluded[it->second];
      }
      if (!touches || !only_excluded) continue;
      for (const Observation& ob : point.observations)
        if (const auto it = index_of.find(ob.keyframe_id); it != index_of.end() && !in[it->second])
          in[it->second] = grew = true;
    }
  }
  std::vector<std::size_t> group;
  for (std::size_t k = 0; k < n; ++k)
    if (in[k]) group.push_back(k);
  return group;
}

// The project with the group moved by its own registration (cad_from_part), and the points only
// the group observes with it; counts those points.
ProjectData MovedGroup(const ProjectData& project, const std::vector<std::size_t>& group,
                       const std::vector<std::int64_t>& group_keyframes, const Sim3d& cad_from_part,
                       int* points_moved) {
  ProjectData moved = project;
  for (std::size_t k : group)
    moved.keyframe_cam_from_cad[k] =
        TransformPose(project.map.keyframes[k].cam_from_world, cad_from_part);
  std::set<std::int64_t> group_ids(group_keyframes.begin(), group_keyframes.end());
  for (std::size_t i = 0; i < project.map.points.size(); ++i) {
    const MapPoint& point = project.map.points[i];
    bool own = !point.observations.empty();
    for (const Observation& ob : point.observations) own &= group_ids.count(ob.keyframe_id) > 0;
    if (!own) continue;
    moved.point_in_cad[i] = cad_from_part * point.position;
    ++*points_moved;
  }
  return moved;
}

// The check of the moved project: trusted, the project's registration keyframes and the group's;
// placed, the keyframes relocalised before.
KeyframeCheckOptions CheckAfterPlacing(const ProjectData& project,
                                       const RegistrationReport& group_registration,
                                       const KeyframeCheckOptions& options) {
  KeyframeCheckOptions check = options;
  check.trusted_keyframes = RegistrationKeyframes(project.registration);
  check.trusted_keyframes.push_back(group_registration.keyframe0);
  check.trusted_keyframes.push_back(group_registration.keyframe1);
  for (std::size_t k = 0; k < project.map.keyframes.size(); ++k)
    if (project.keyframe_checks[k].state == "relocalised")
      check.placed_keyframes.push_back(project.map.keyframes[k].id);
  return check;
}

// The clicked keyframe's index when it is one the check excluded; otherwise why not.
Result<std::size_t> ExcludedClickedKeyframe(const ProjectData& project,
                                            const RegistrationClicks& clicks) {
  if (!project.registered)
    return Error{"the project is not registered: register it first (plumbline register)"};
  if (project.keyframe_checks.size() != project.map.keyframes.size())
    return Error{
        "the project's keyframes were not checked against the model: register it again without "
        "--no-check"};
  const Result<std::int64_t> id = ResolveClickedKeyframe(clicks, project.map);
  if (!id) return id.error();
  std::size_t k0 = 0;
  while (project.map.keyframes[k0].id != *id) ++k0;
  const KeyframeCheck& c0 = project.keyframe_checks[k0];
  if (c0.state != "excluded") {
    int excluded = 0;
    for (const KeyframeCheck& c : project.keyframe_checks) excluded += c.state == "excluded";
    return Error{"keyframe " + std::to_string(*id) + " (" + project.map.keyframes[k0].image +
                 ") is not excluded (" + c0.state +
                 "): place moves keyframes the check excluded, and this project has " +
                 std::to_string(excluded) + (excluded ? "; click in one of them" : "")};
  }
  return k0;
}

// Marks the placed group's keyframes "relocalised", keeping the new check's reason.
void MarkPlaced(const std::vector<std::size_t>& group, const KeyframeCheckReport& again,
                std::int64_t clicked_id, int points_moved, ProjectData& moved) {
  for (std::size_t k : group) {
    KeyframeCheck c = again.keyframes[k];
    c.state = "relocalised";
    char buf[200];
    std::snprintf(
        buf, sizeof buf,
        "placed with its group of %zu keyframes by clicks of its own in keyframe %lld (refined "
        "registration of the group, %d points); then: ",
        group.size(), static_cast<long long>(clicked_id), points_moved);
    c.reason = buf + again.keyframes[k].reason;
    moved.keyframe_checks[k] = c;
  }
}

}  // namespace

std::vector<std::int64_t> RegistrationKeyframes(const RegistrationRecord& registration) {
  std::vector<std::int64_t> out;
  for (const std::int64_t id : {registration.keyframe0, registration.keyframe1})
    if (id >= 0) out.push_back(id);
  return out;
}

PlaceReport PlaceByClicks(ProjectData& project, const CadModel& cad, const RayCaster& scene,
                          const RegistrationClicks& clicks, const PlaceOptions& o) {
  PlaceReport r;
  auto fail = [&r](std::string message) {
    r.message = std::move(message);
    return r;
  };
  if (Status s = o.Check(); !s) return fail(s.error().message);
  const std::size_t n = project.map.keyframes.size();
  const Result<std::size_t> clicked = ExcludedClickedKeyframe(project, clicks);
  if (!clicked) return fail(clicked.error().message);
  const std::size_t k0 = *clicked;
  const std::int64_t clicked_id = project.map.keyframes[k0].id;
  const std::vector<std::size_t> group = ExcludedGroup(project, k0);
  for (std::size_t k : group) r.keyframes.push_back(project.map.keyframes[k].id);
  if (group.size() < 2)
    return fail(
        "keyframe " + std::to_string(clicked_id) +
        " shares map points with no other excluded keyframe: one image "
        "cannot be registered on its own (the NCC matching needs a second keyframe of its group)");

  std::vector<bool> keep(n, false);
  for (std::size_t k : group) keep[k] = true;
  const SlamMap part = SubMap(project.map, keep);
  RegistrationInput input{&part, &scene, project.images_dir, clicks};
  r.registration = RegisterMap(input, o.registration);
  if (!r.registration.success)
    return fail("registering the group of " + std::to_string(group.size()) +
                " keyframes: " + r.registration.message);
  const Sim3d& cad_from_part = r.registration.cad_from_map;

  ProjectData moved = MovedGroup(project, group, r.keyframes, cad_from_part, &r.points_moved);
  const KeyframeCheckOptions check = CheckAfterPlacing(project, r.registration, o.check);
  auto db = SpatialDatabase::FromData(moved, cad);
  if (!db) return fail(db.error().message);
  const KeyframeCheckReport again = CheckKeyframes(**db, check);
  if (!again.error.empty()) return fail(again.error);
  std::string disagreeing;
  int still = 0;
  for (std::size_t k : group)
    if (again.keyframes[k].state == "excluded") {
      if (still++ == 0)
        disagreeing = project.map.keyframes[k].image + ": " + again.keyframes[k].reason;
    }
  if (still > 0)
    return fail("placed by these clicks, " + std::to_string(still) + " of the group's " +
                std::to_string(group.size()) + " keyframes still disagree with the model (" +
                disagreeing + "); the project is unchanged");
  MarkPlaced(group, again, clicked_id, r.points_moved, moved);
  project = std::move(moved);
  r.counts = {{"agrees", 0}, {"undecided", 0}, {"excluded", 0}, {"relocalised", 0}};
  for (const KeyframeCheck& c : project.keyframe_checks) ++r.counts[c.state];
  r.success = true;
  return r;
}

}  // namespace plumbline
