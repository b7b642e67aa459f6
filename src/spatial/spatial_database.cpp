#include "plumbline/spatial/spatial_database.hpp"

#include <algorithm>
#include <future>
#include <optional>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/project/project_paths.hpp"

namespace plumbline {

Result<std::unique_ptr<SpatialDatabase>> SpatialDatabase::Open(const std::filesystem::path& file,
                                                               const std::string& flight) {
  // The model's path is in the project's meta table: the model and its BVH are read and built on
  // a second thread while this one reads the project's tables (at 1M points and 1M triangles each
  // is about half the open). Errors keep their order: the project's first, then the model's.
  auto inputs = LoadProjectPaths(file);
  if (!inputs) return inputs.error();
  std::unique_ptr<SpatialDatabase> db(new SpatialDatabase);
  const std::filesystem::path cad_path = inputs->cad_model.empty()
                                             ? std::filesystem::path()
                                             : ResolveInputPath(inputs->cad_model, file);
  std::future<std::optional<Error>> scene = std::async(std::launch::async, [&] {
    if (cad_path.empty()) return std::optional<Error>();
    std::error_code ec;
    if (!std::filesystem::exists(cad_path, ec))
      return std::optional<Error>(Error{file.string() + ": its CAD model " + cad_path.string() +
                                        " is not there (moved? plumbline relink " + file.string() +
                                        " --model FILE)"});
    auto cad = LoadCadModel(cad_path);
    if (!cad) return std::optional<Error>(cad.error());
    db->cad_ = std::move(*cad);
    db->scene_ = std::make_unique<RayCaster>(db->cad_);
    return std::optional<Error>();
  });
  auto project = LoadProject(file);
  const std::optional<Error> scene_error = scene.get();  // rethrows what the thread threw
  if (!project) return project.error();
  if (Status chosen = SelectFlight(*project, flight); !chosen)
    return Error{file.string() + ": " + chosen.error().message};
  if (project->cad_model.empty()) return Error{file.string() + ": the project names no CAD model"};
  if (scene_error) return *scene_error;
  const std::filesystem::path images = ResolveInputPath(project->images_dir, file);
  if (Status s = db->Assemble(std::move(*project)); !s)
    return Error{file.string() + ": " + s.error().message};
  db->images_dir_ = images;
  return db;
}

Result<std::unique_ptr<SpatialDatabase>> SpatialDatabase::FromData(ProjectData project,
                                                                   CadModel cad) {
  std::unique_ptr<SpatialDatabase> db(new SpatialDatabase);
  if (Status s = CheckAligned(project); !s) return s.error();
  db->cad_ = std::move(cad);
  db->scene_ = std::make_unique<RayCaster>(db->cad_);
  if (Status s = db->Assemble(std::move(project)); !s) return s.error();
  return db;
}

Status SpatialDatabase::CheckAligned(const ProjectData& project) {
  if (!project.registered)
    return Error{"the project is not registered yet (run plumbline register)"};
  if (project.map.points.empty()) return Error{"the project's map has no points"};
  if (project.map.keyframes.empty()) return Error{"the project's map has no keyframes"};
  if (project.point_in_cad.size() != project.map.points.size() ||
      project.keyframe_cam_from_cad.size() != project.map.keyframes.size())
    return Error{"the project's aligned database does not match its map"};
  return Ok{};
}

Status SpatialDatabase::Assemble(ProjectData project) {
  if (Status s = CheckAligned(project); !s) return s;
  project_ = std::move(project);
  images_dir_ = project_.images_dir;
  if (!cad_.Bounds().isEmpty()) model_centre_ = cad_.Bounds().center();
  points_ = KdTree(project_.point_in_cad);
  for (const Keyframe& kf : project_.map.keyframes) {
    int index = -1;
    for (size_t c = 0; c < project_.map.cameras.size(); ++c)
      if (project_.map.cameras[c].id == kf.camera_id) index = static_cast<int>(c);
    if (index < 0) return Error{"keyframe " + std::to_string(kf.id) + " names an unknown camera"};
    camera_index_.push_back(index);
  }
  for (const Camera& cam : project_.map.cameras) {
    double slack = 2.0;
    for (double fx : {0.0, 0.5, 1.0})
      for (double fy : {0.0, 0.5, 1.0}) {
        const Eigen::Vector2d px(fx * (cam.width - 1), fy * (cam.height - 1));
        slack = std::max(slack, (cam.UndistortPixel(px) - px).norm() + 2.0);
      }
    slack_px_.push_back(slack);
    const double left = cam.cx + slack, right = cam.width - 1 + slack - cam.cx;
    const double top = cam.cy + slack, bottom = cam.height - 1 + slack - cam.cy;
    Frustum f;
    f.tests << 0, 0, 1, cam.fx, 0, left, -cam.fx, 0, right, 0, cam.fy, top, 0, -cam.fy, bottom;
    for (int side = 0; side < 4; ++side) f.inward[side] = f.tests.row(side + 1).normalized();
    frustum_.push_back(f);
  }
  excluded_.assign(project_.map.keyframes.size(), false);
  for (std::size_t k = 0; k < project_.keyframe_checks.size() && k < excluded_.size(); ++k)
    excluded_[k] = project_.keyframe_checks[k].state == "excluded";
  for (const Rigid3d& pose : project_.keyframe_cam_from_cad)
    geometry_.push_back({pose.R(), pose.translation, pose.Center()});
  return Ok{};
}

const Camera& SpatialDatabase::CameraOf(std::size_t k) const {
  return project_.map.cameras[camera_index_[k]];
}

std::filesystem::path SpatialDatabase::ImagePath(std::size_t k) const {
  return images_dir_ / project_.map.keyframes[k].image;
}

}  // namespace plumbline
