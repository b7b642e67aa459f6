#include "plumbline/spatial/project_planes.hpp"

#include <unordered_set>

namespace plumbline {

PlaneFitReport FitProjectPlanes(ProjectData* project, const PlaneFitOptions& options) {
  PLUMBLINE_CHECK(project && project->registered, "planes are fitted to a registered project");
  // Points that only excluded keyframes observe are where a wrong pose put them (a glued facade, a
  // split reconstruction's unplaced part): they would fit planes the building does not have.
  std::unordered_set<std::int64_t> excluded;
  for (const KeyframeCheck& c : project->keyframe_checks)
    if (c.state == "excluded") excluded.insert(c.keyframe_id);
  std::vector<std::size_t> used;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < project->point_in_cad.size(); ++i) {
    const auto& observations = project->map.points[i].observations;
    bool only_excluded = !excluded.empty() && !observations.empty();
    for (const Observation& ob : observations) only_excluded &= excluded.count(ob.keyframe_id) > 0;
    if (only_excluded) continue;
    used.push_back(i);
    points.push_back(project->point_in_cad[i]);
  }
  PlaneFitReport fit = FitPlanes(points, options);
  project->planes.clear();
  for (const Plane& p : fit.planes)
    project->planes.push_back(
        {p.normal, p.offset, p.bounds, p.rms_m, static_cast<int>(p.inliers.size())});
  project->point_plane.assign(project->point_in_cad.size(), -1);
  for (std::size_t j = 0; j < used.size() && j < fit.point_plane.size(); ++j)
    project->point_plane[used[j]] = fit.point_plane[j];
  // The report in the project's point indices.
  for (Plane& p : fit.planes)
    for (int& i : p.inliers) i = static_cast<int>(used[i]);
  fit.point_plane = project->point_plane;
  return fit;
}

}  // namespace plumbline
