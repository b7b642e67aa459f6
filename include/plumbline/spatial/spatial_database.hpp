// The spatial database (paper section 5.4): the registered project — keyframe poses and map
// points in the CAD frame, each point tagged with its source keyframe — plus the CAD model's BVH
// and a kd-tree over the points, ready for click-to-query.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/spatial/kd_tree.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

class SpatialDatabase {
 public:
  // Opens a registered project and the CAD model it names, for the flight `flight` names
  // (SelectFlight: "" = the latest). Errors: the project's (missing, not a project, older schema,
  // ...), no such flight, an unregistered flight, an empty map, an unreadable model.
  static Result<std::unique_ptr<SpatialDatabase>> Open(const std::filesystem::path& project_file,
                                                       const std::string& flight = "");
  // From data already in memory (tests, the app). The project must be registered.
  static Result<std::unique_ptr<SpatialDatabase>> FromData(ProjectData project, CadModel cad);

  // The BVH refers to cad_: the database never moves (hold it by unique_ptr).
  SpatialDatabase(const SpatialDatabase&) = delete;
  SpatialDatabase& operator=(const SpatialDatabase&) = delete;

  const ProjectData& project() const { return project_; }
  const CadModel& cad() const { return cad_; }
  const RayCaster& scene() const { return *scene_; }
  const KdTree& points() const { return points_; }
  const Eigen::Vector3d& model_centre() const { return model_centre_; }  // of the CAD bounding box
  const Camera& CameraOf(std::size_t keyframe_index) const;
  // How far (pixels) the lens moves a point at the image border from its pinhole projection, plus
  // a margin: the pinhole culling of click-to-query widens the image by this much.
  double DistortionSlackPx(std::size_t keyframe_index) const {
    return slack_px_[camera_index_[keyframe_index]];
  }
  // The pinhole image of keyframe k's camera, widened by DistortionSlackPx, as tests in the
  // camera frame without a division: p projects inside when (tests * p)[0] > 0 (in front) and the
  // other four are >= 0 (u >= -slack <=> fx x + (cx + slack) z >= 0, and so on for the other
  // sides). inward holds the unit normals of the four side planes (all through the centre), so
  // that a sphere wholly outside one of them cannot show anywhere in the image.
  struct Frustum {
    Eigen::Matrix<double, 5, 3> tests;
    std::array<Eigen::Vector3d, 4> inward;
  };
  const Frustum& WidenedFrustum(std::size_t keyframe_index) const {
    return frustum_[camera_index_[keyframe_index]];
  }
  // cam_from_cad of keyframe k as a matrix and its centre, precomputed for the per-query loops.
  struct KeyframeGeometry {
    Eigen::Matrix3d R;
    Eigen::Vector3d t, centre;
  };
  const KeyframeGeometry& Geometry(std::size_t keyframe_index) const {
    return geometry_[keyframe_index];
  }
  // Whether the keyframe check excluded it (its pose disagrees with the model): it is in no
  // ranked view, so queries, inspection and texturing leave it out.
  bool Excluded(std::size_t keyframe_index) const { return excluded_[keyframe_index]; }
  // Keyframe images are resolved against the project's images_dir.
  std::filesystem::path ImagePath(std::size_t keyframe_index) const;

 private:
  SpatialDatabase() = default;
  static Status CheckAligned(const ProjectData& project);
  // Takes the project in and builds what queries need of it; cad_ and scene_ are set already.
  Status Assemble(ProjectData project);
  ProjectData project_;
  CadModel cad_;
  std::unique_ptr<RayCaster> scene_;
  KdTree points_;
  std::vector<int> camera_index_;  // per keyframe, into project_.map.cameras
  std::vector<KeyframeGeometry> geometry_;
  std::vector<double> slack_px_;  // per camera
  std::vector<Frustum> frustum_;  // per camera
  std::filesystem::path images_dir_;
  std::vector<bool> excluded_;
  Eigen::Vector3d model_centre_ =
      Eigen::Vector3d::Zero();  // resolved against the project file's folder
};

}  // namespace plumbline
