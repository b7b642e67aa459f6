#include "plumbline/spatial/spatial_database.hpp"

#include <algorithm>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/project/project_paths.hpp"

namespace plumbline {

Result<std::unique_ptr<SpatialDatabase>> SpatialDatabase::Open(const std::filesystem::path& file) {
  auto project = LoadProject(file);
  if (!project) return project.error();
  if (project->cad_model.empty()) return Error{file.string() + ": the project names no CAD model"};
  const std::filesystem::path cad_path = ResolveInputPath(project->cad_model, file);
  std::error_code ec;
  if (!std::filesystem::exists(cad_path, ec))
    return Error{file.string() + ": its CAD model " + cad_path.string() +
                 " is not there (moved? plumbline relink " + file.string() + " --model FILE)"};
  auto cad = LoadCadModel(cad_path);
  if (!cad) return cad.error();
  const std::filesystem::path images = ResolveInputPath(project->images_dir, file);
  auto db = FromData(std::move(*project), std::move(*cad));
  if (!db) return Error{file.string() + ": " + db.error().message};
  (*db)->images_dir_ = images;
  return db;
}

Result<std::unique_ptr<SpatialDatabase>> SpatialDatabase::FromData(ProjectData project,
                                                                   CadModel cad) {
  if (!project.registered)
    return Error{"the project is not registered yet (run plumbline register)"};
  if (project.map.points.empty()) return Error{"the project's map has no points"};
  if (project.map.keyframes.empty()) return Error{"the project's map has no keyframes"};
  if (project.point_in_cad.size() != project.map.points.size() ||
      project.keyframe_cam_from_cad.size() != project.map.keyframes.size())
    return Error{"the project's aligned database does not match its map"};
  std::unique_ptr<SpatialDatabase> db(new SpatialDatabase);
  db->project_ = std::move(project);
  db->cad_ = std::move(cad);
  db->images_dir_ = db->project_.images_dir;
  db->scene_ = std::make_unique<RayCaster>(db->cad_);
  if (!db->cad_.Bounds().isEmpty()) db->model_centre_ = db->cad_.Bounds().center();
  db->points_ = KdTree(db->project_.point_in_cad);
  for (const Keyframe& kf : db->project_.map.keyframes) {
    int index = -1;
    for (size_t c = 0; c < db->project_.map.cameras.size(); ++c)
      if (db->project_.map.cameras[c].id == kf.camera_id) index = static_cast<int>(c);
    if (index < 0) return Error{"keyframe " + std::to_string(kf.id) + " names an unknown camera"};
    db->camera_index_.push_back(index);
  }
  for (const Camera& cam : db->project_.map.cameras) {
    double slack = 2.0;
    for (double fx : {0.0, 0.5, 1.0})
      for (double fy : {0.0, 0.5, 1.0}) {
        const Eigen::Vector2d px(fx * (cam.width - 1), fy * (cam.height - 1));
        slack = std::max(slack, (cam.UndistortPixel(px) - px).norm() + 2.0);
      }
    db->slack_px_.push_back(slack);
    const double left = cam.cx + slack, right = cam.width - 1 + slack - cam.cx;
    const double top = cam.cy + slack, bottom = cam.height - 1 + slack - cam.cy;
    Frustum f;
    f.tests << 0, 0, 1, cam.fx, 0, left, -cam.fx, 0, right, 0, cam.fy, top, 0, -cam.fy, bottom;
    for (int side = 0; side < 4; ++side) f.inward[side] = f.tests.row(side + 1).normalized();
    db->frustum_.push_back(f);
  }
  db->excluded_.assign(db->project_.map.keyframes.size(), false);
  for (std::size_t k = 0; k < db->project_.keyframe_checks.size() && k < db->excluded_.size(); ++k)
    db->excluded_[k] = db->project_.keyframe_checks[k].state == "excluded";
  for (const Rigid3d& pose : db->project_.keyframe_cam_from_cad)
    db->geometry_.push_back({pose.R(), pose.translation, pose.Center()});
  return db;
}

const Camera& SpatialDatabase::CameraOf(std::size_t k) const {
  return project_.map.cameras[camera_index_[k]];
}

std::filesystem::path SpatialDatabase::ImagePath(std::size_t k) const {
  return images_dir_ / project_.map.keyframes[k].image;
}

}  // namespace plumbline
