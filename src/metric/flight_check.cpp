// CheckFlightAgainstFlights: a registered flight's keyframes checked beside the registered
// flights' (flight_registration.hpp).
#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

#include "plumbline/metric/flight_registration.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

Status FlightCheckOptions::Check() const {
  namespace rule = option_rules;
  return rule::FirstError({
      rule::CountAtLeast("reference_keyframes", reference_keyframes, 1),
      rule::Fraction("max_excluded_share", max_excluded_share),
      rule::Within("check", check.Check()),
  });
}

namespace {

// Appends `flight`'s keyframes `which` (and the points they observe, and their cameras) to
// `combined` with new ids, each image an absolute path; returns the new ids.
std::vector<std::int64_t> Append(const ProjectFlight& flight, const std::vector<std::size_t>& which,
                                 const std::filesystem::path& images_dir, ProjectData& combined) {
  std::unordered_map<int, int> camera_id;
  std::unordered_map<std::int64_t, std::int64_t> keyframe_id;
  std::vector<std::int64_t> ids;
  for (std::size_t k : which) {
    const Keyframe& original = flight.map.keyframes[k];
    if (!camera_id.count(original.camera_id)) {
      Camera c = *flight.map.FindCamera(original.camera_id);
      c.id = static_cast<int>(combined.map.cameras.size());
      camera_id[original.camera_id] = c.id;
      combined.map.cameras.push_back(c);
    }
    Keyframe kf = original;
    kf.id = static_cast<std::int64_t>(combined.map.keyframes.size());
    kf.camera_id = camera_id[original.camera_id];
    kf.image = std::filesystem::absolute(images_dir / original.image).string();
    keyframe_id[original.id] = kf.id;
    ids.push_back(kf.id);
    combined.map.keyframes.push_back(kf);
    combined.keyframe_cam_from_cad.push_back(flight.keyframe_cam_from_cad[k]);
  }
  for (std::size_t p = 0; p < flight.map.points.size(); ++p) {
    MapPoint point = flight.map.points[p];
    point.observations.clear();
    for (const Observation& o : flight.map.points[p].observations)
      if (const auto it = keyframe_id.find(o.keyframe_id); it != keyframe_id.end())
        point.observations.push_back({it->second, o.pixel});
    if (point.observations.empty()) continue;
    point.id = static_cast<std::int64_t>(combined.map.points.size());
    const auto ref = keyframe_id.find(point.reference_keyframe);
    point.reference_keyframe = ref == keyframe_id.end() ? -1 : ref->second;
    combined.map.points.push_back(point);
    combined.point_in_cad.push_back(flight.point_in_cad[p]);
  }
  return ids;
}

}  // namespace

FlightCheckReport CheckFlightAgainstFlights(const ProjectData& project,
                                            const std::filesystem::path& project_file,
                                            const ProjectFlight& flight,
                                            const std::filesystem::path& images_dir,
                                            const CadModel& cad, const FlightCheckOptions& o) {
  FlightCheckReport r;
  if (Status s = o.Check(); !s) {
    r.message = s.error().message;
    return r;
  }
  // The registered keyframes first (their runs trusted), then every keyframe of the new flight.
  ProjectData combined;
  combined.registered = true;
  combined.registration.method = "flights";
  std::vector<const ProjectFlight*> flights{&project};
  for (const ProjectFlight& f : project.other_flights) flights.push_back(&f);
  std::vector<std::pair<const ProjectFlight*, std::size_t>> kept;
  for (const ProjectFlight* f : flights)
    for (std::size_t k = 0; f->registered && k < f->map.keyframes.size(); ++k)
      if (f->keyframe_checks.empty() || f->keyframe_checks[k].state != "excluded")
        kept.push_back({f, k});
  const std::size_t n = std::min<std::size_t>(kept.size(), o.reference_keyframes);
  std::map<const ProjectFlight*, std::vector<std::size_t>> chosen;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& [f, k] = kept[n == 1 ? 0 : i * (kept.size() - 1) / (n - 1)];
    if (chosen[f].empty() || chosen[f].back() != k) chosen[f].push_back(k);
  }
  KeyframeCheckOptions check = o.check;
  for (const auto& [f, which] : chosen) {
    const std::vector<std::int64_t> ids =
        Append(*f, which, ResolveInputPath(f->images_dir, project_file), combined);
    check.trusted_keyframes.insert(check.trusted_keyframes.end(), ids.begin(), ids.end());
  }
  const std::size_t first_new = combined.map.keyframes.size();
  std::vector<std::size_t> all(flight.map.keyframes.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  // The new flight's keyframes are a part of the map of their own (no point is in both flights):
  // placed, they are checked as the registered part is.
  const std::vector<std::int64_t> new_ids = Append(flight, all, images_dir, combined);
  check.placed_keyframes.insert(check.placed_keyframes.end(), new_ids.begin(), new_ids.end());
  auto db = SpatialDatabase::FromData(std::move(combined), cad);
  if (!db) {
    r.message = db.error().message;
    return r;
  }
  r.check = CheckKeyframes(**db, check);
  if (!r.check.error.empty()) {
    r.message = "the check against the registered flights could not run: " + r.check.error;
    return r;
  }
  for (std::size_t k = first_new; k < r.check.keyframes.size(); ++k) {
    ++r.keyframes;
    r.excluded += r.check.keyframes[k].state == "excluded";
  }
  r.pairs_with_registered = r.check.pairs_compared;
  r.agreeing = r.check.pairs_agreeing;
  r.disagreeing = r.check.pairs_disagreeing;
  r.agrees = r.keyframes > 0 && r.excluded <= o.max_excluded_share * r.keyframes;
  if (!r.agrees)
    r.message = std::to_string(r.excluded) + " of its " + std::to_string(r.keyframes) +
                " keyframes disagree with what the registered flights show of the same walls (" +
                std::to_string(r.disagreeing) + " of " + std::to_string(r.pairs_with_registered) +
                " view pairs disagree): it matched another part of the building (a repetitive "
                "facade?). Register it by clicks instead (--clicks FILE)";
  return r;
}

}  // namespace plumbline
