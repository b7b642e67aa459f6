// FindProblem: the consistency rules that SaveProject enforces before writing and LoadProject
// after reading, so that a saved project always loads and a loaded one is always usable.
#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "project_schema.hpp"

namespace plumbline::project_schema {
namespace {

bool Finite(const Rigid3d& pose) {
  return pose.rotation.coeffs().allFinite() && pose.translation.allFinite();
}

std::string FindMapProblem(const SlamMap& map) {
  std::unordered_set<int> camera_ids;
  for (const Camera& c : map.cameras) {
    const std::string name = "camera " + std::to_string(c.id);
    if (!camera_ids.insert(c.id).second) return name + ": id is used twice";
    if (const std::string why = c.Validate(); !why.empty()) return name + ": " + why;
  }
  std::unordered_set<std::int64_t> keyframe_ids;
  for (const Keyframe& k : map.keyframes) {
    const std::string name = "keyframe " + std::to_string(k.id);
    if (!keyframe_ids.insert(k.id).second) return name + ": id is used twice";
    if (!camera_ids.count(k.camera_id))
      return name + ": refers to camera " + std::to_string(k.camera_id) + ", which is not there";
    if (!Finite(k.cam_from_world)) return name + ": cam_from_map is not finite";
    if (!std::isfinite(k.timestamp)) return name + ": timestamp is not finite";
  }
  std::unordered_set<std::int64_t> point_ids;
  for (const MapPoint& p : map.points) {
    const std::string name = "map point " + std::to_string(p.id);
    if (!point_ids.insert(p.id).second) return name + ": id is used twice";
    if (!p.position.allFinite()) return name + ": position is not finite";
    if (p.reference_keyframe != -1 && !keyframe_ids.count(p.reference_keyframe))
      return name + ": reference keyframe " + std::to_string(p.reference_keyframe) +
             " is not there";
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      const Observation& o = p.observations[i];
      if (!keyframe_ids.count(o.keyframe_id))
        return name + ": observation " + std::to_string(i) + " refers to keyframe " +
               std::to_string(o.keyframe_id) + ", which is not there";
      if (!o.pixel.allFinite())
        return name + ": observation " + std::to_string(i) + " has a non-finite pixel";
    }
  }
  return {};
}

// Planes are fitted to point_in_cad (paper section 5.3), so they and the assignment exist only in
// a registered project; inlier_count is redundant with the assignment and is checked against it,
// so that a hand-edited or truncated assignment cannot pass as the fitted one.
std::string FindPlaneProblem(const ProjectFlight& project) {
  const std::vector<ProjectPlane>& planes = project.planes;
  const std::vector<int>& point_plane = project.point_plane;
  if (planes.empty() && point_plane.empty()) return {};
  if (!project.registered)
    return "planes and the point-plane assignment are CAD-frame data, but the project is not "
           "registered";
  const std::size_t points = project.map.points.size();
  if (point_plane.size() != points)
    return "the point-plane assignment has " + std::to_string(point_plane.size()) +
           " entries for " + std::to_string(points) + " map points (it must be one per point)";
  std::vector<int> assigned(planes.size(), 0);
  for (std::size_t i = 0; i < points; ++i) {
    const int k = point_plane[i];
    if (k < -1 || k >= static_cast<int>(planes.size()))
      return "map point " + std::to_string(project.map.points[i].id) + ": plane " +
             std::to_string(k) + " is not -1 (outlier) or one of the " +
             std::to_string(planes.size()) + " planes";
    if (k >= 0) ++assigned[k];
  }
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const ProjectPlane& p = planes[k];
    const std::string name = "plane " + std::to_string(k);
    if (!p.normal.allFinite() || !std::isfinite(p.offset) || !p.bounds.min().allFinite() ||
        !p.bounds.max().allFinite() || !std::isfinite(p.rms_m))
      return name + ": a value is not finite";
    // Fitted normals are unit to rounding; a looser one would make offset a distance in no unit.
    if (std::abs(p.normal.norm() - 1.0) > 1e-6) return name + ": normal is not unit length";
    if (p.rms_m < 0) return name + ": rms_m is negative";
    if (p.inlier_count != assigned[k])
      return name + ": inlier_count is " + std::to_string(p.inlier_count) + " but " +
             std::to_string(assigned[k]) + " map points are assigned to it";
  }
  return {};
}

// Measurements refer to keyframes by id; their numbers are what the list shows, so they must be
// finite and a distance or sigma never negative.
std::string FindMeasurementProblem(const ProjectFlight& project) {
  std::unordered_set<std::int64_t> keyframe_ids, ids;
  for (const Keyframe& k : project.map.keyframes) keyframe_ids.insert(k.id);
  for (const ProjectMeasurement& m : project.measurements) {
    const std::string name = "measurement " + std::to_string(m.id);
    if (!ids.insert(m.id).second) return name + ": id is used twice";
    if (!keyframe_ids.count(m.keyframe_id))
      return name + ": refers to keyframe " + std::to_string(m.keyframe_id) +
             ", which is not there";
    if (!m.from_px.allFinite() || !m.to_px.allFinite() || !std::isfinite(m.distance_m) ||
        !std::isfinite(m.sigma_m))
      return name + ": a value is not finite";
    if (m.distance_m < 0 || m.sigma_m < 0) return name + ": distance or sigma is negative";
  }
  return {};
}

// The region is a set of element names kept in order: each once, none empty (an empty name would
// be a prefix of every element's name to the texturing's region resolver).
std::string FindRegionProblem(const ProjectData& project) {
  std::unordered_set<std::string> names;
  for (std::size_t i = 0; i < project.region.size(); ++i) {
    const std::string& name = project.region[i];
    if (name.empty()) return "region entry " + std::to_string(i) + " is an empty element name";
    if (!names.insert(name).second) return "region element '" + name + "' is listed twice";
  }
  return {};
}

// One check per keyframe, in map order, only for a registered map, with a known state.
std::string FindKeyframeCheckProblem(const ProjectFlight& project) {
  if (project.keyframe_checks.empty()) return {};
  if (!project.registered) return "keyframe checks in a project that is not registered";
  if (project.keyframe_checks.size() != project.map.keyframes.size())
    return "keyframe checks: " + std::to_string(project.keyframe_checks.size()) + " for " +
           std::to_string(project.map.keyframes.size()) +
           " keyframes (one per keyframe, in map order)";
  for (std::size_t i = 0; i < project.keyframe_checks.size(); ++i) {
    const KeyframeCheck& c = project.keyframe_checks[i];
    if (c.keyframe_id != project.map.keyframes[i].id)
      return "keyframe check " + std::to_string(i) + ": names keyframe " +
             std::to_string(c.keyframe_id) + ", expected " +
             std::to_string(project.map.keyframes[i].id);
    if (c.state != "agrees" && c.state != "undecided" && c.state != "excluded" &&
        c.state != "relocalised")
      return "keyframe check of keyframe " + std::to_string(c.keyframe_id) + ": unknown state '" +
             c.state + "'";
    if (c.windows_agreeing > c.windows_expected || c.points_on_model > c.points)
      return "keyframe check of keyframe " + std::to_string(c.keyframe_id) +
             ": more agreeing than checked";
  }
  return {};
}

std::string FindFlightProblem(const ProjectFlight& project) {
  if (std::string why = FindKeyframeCheckProblem(project); !why.empty()) return why;
  if (std::string why = FindMapProblem(project.map); !why.empty()) return why;
  if (std::string why = FindPlaneProblem(project); !why.empty()) return why;
  if (std::string why = FindMeasurementProblem(project); !why.empty()) return why;
  if (!project.registered) return {};
  const RegistrationRecord& r = project.registration;
  const Sim3d& sim = r.cad_from_map;
  if (!std::isfinite(sim.scale) || sim.scale <= 0)
    return "registration: scale " + std::to_string(sim.scale) + " is not positive and finite";
  if (!sim.rotation.coeffs().allFinite() || !sim.translation.allFinite())
    return "registration: cad_from_map is not finite";
  for (const auto& [name, sigma] : {std::pair{"scale_sigma_rel", r.scale_sigma_rel},
                                    std::pair{"rotation_sigma_deg", r.rotation_sigma_deg},
                                    std::pair{"translation_sigma_m", r.translation_sigma_m}})
    if (!std::isfinite(sigma) || sigma < 0)
      return std::string("registration: ") + name + " " + std::to_string(sigma) +
             " is not finite and >= 0";
  if (project.keyframe_cam_from_cad.size() != project.map.keyframes.size() ||
      project.point_in_cad.size() != project.map.points.size())
    return "registered, but the CAD-frame poses and points are not one per keyframe and point";
  for (std::size_t i = 0; i < project.keyframe_cam_from_cad.size(); ++i)
    if (!Finite(project.keyframe_cam_from_cad[i]))
      return "keyframe " + std::to_string(project.map.keyframes[i].id) +
             ": cam_from_cad is not finite";
  for (std::size_t i = 0; i < project.point_in_cad.size(); ++i)
    if (!project.point_in_cad[i].allFinite())
      return "map point " + std::to_string(project.map.points[i].id) +
             ": CAD-frame position is not finite";
  return {};
}

// Flight ids unique and positive; dates YYYY-MM-DD, each once (undated: only older files' one).
std::string FindFlightListProblem(const std::vector<const ProjectFlight*>& flights) {
  std::unordered_set<std::int64_t> ids;
  std::unordered_set<std::string> dates;
  for (const ProjectFlight* f : flights) {
    const std::string name = "flight " + std::to_string(f->flight_id);
    if (f->flight_id < 1) return name + ": id is not positive";
    if (!ids.insert(f->flight_id).second) return name + ": id is used twice";
    if (f->date.empty()) continue;
    if (!IsFlightDate(f->date)) return name + ": date '" + f->date + "' is not YYYY-MM-DD";
    if (!dates.insert(f->date).second) return name + ": date " + f->date + " is used twice";
  }
  return {};
}

}  // namespace

std::string FindProblem(const ProjectData& project) {
  // In id order, whichever is chosen: the same file gets the same message.
  std::vector<const ProjectFlight*> flights{&project};
  for (const ProjectFlight& f : project.other_flights) flights.push_back(&f);
  std::sort(flights.begin(), flights.end(), [](const ProjectFlight* a, const ProjectFlight* b) {
    return a->flight_id < b->flight_id;
  });
  if (std::string why = FindFlightListProblem(flights); !why.empty()) return why;
  for (const ProjectFlight* f : flights) {
    std::string why = FindFlightProblem(*f);
    if (why.empty()) continue;
    if (flights.size() == 1) return why;
    return "flight " + std::to_string(f->flight_id) +
           (f->date.empty() ? "" : " (" + f->date + ")") + ": " + why;
  }
  return FindRegionProblem(project);
}

}  // namespace plumbline::project_schema
