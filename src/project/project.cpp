// ApplyRegistration; saving and loading are in project_save.cpp and project_load.cpp.
#include "plumbline/project/project.hpp"

namespace plumbline {

void ApplyRegistration(ProjectFlight& project) {
  const Sim3d& cad_from_map = project.registration.cad_from_map;
  const SlamMap& map = project.map;
  project.keyframe_cam_from_cad.clear();
  project.keyframe_cam_from_cad.reserve(map.keyframes.size());
  for (const Keyframe& k : map.keyframes)
    project.keyframe_cam_from_cad.push_back(TransformPose(k.cam_from_world, cad_from_map));
  project.point_in_cad.clear();
  project.point_in_cad.reserve(map.points.size());
  for (const MapPoint& p : map.points) project.point_in_cad.push_back(cad_from_map * p.position);
  project.registered = true;
  project.keyframe_checks.clear();  // checks of the previous registration's poses
}

ProjectData MakeRegisteredProject(SlamMap map, RegistrationRecord registration,
                                  std::string site_dir, std::string cad_model,
                                  std::string images_dir) {
  ProjectData project;
  project.site_dir = std::move(site_dir);
  project.cad_model = std::move(cad_model);
  project.images_dir = std::move(images_dir);
  project.map = std::move(map);
  project.registration = std::move(registration);
  ApplyRegistration(project);
  return project;
}

bool SameAlignedMap(const ProjectData& a, const ProjectData& b) {
  if (a.registered != b.registered || a.map.keyframes.size() != b.map.keyframes.size() ||
      a.map.points.size() != b.map.points.size() || a.point_in_cad != b.point_in_cad)
    return false;
  for (std::size_t k = 0; k < a.map.keyframes.size(); ++k)
    if (a.map.keyframes[k].id != b.map.keyframes[k].id) return false;
  return true;
}

}  // namespace plumbline
