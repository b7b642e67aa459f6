#include "outline.hpp"

namespace plumbline::app {

std::vector<Eigen::Vector2d> ProjectFaceOutline(const Camera& camera, const Rigid3d& cam_from_cad,
                                                const ElementFace& face, int samples_per_side) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(4 * samples_per_side);
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector3d& a = face.corners[side];
    const Eigen::Vector3d& b = face.corners[(side + 1) % 4];
    for (int i = 0; i < samples_per_side; ++i) {
      const double t = static_cast<double>(i) / samples_per_side;
      const std::optional<Eigen::Vector2d> px =
          camera.Project(cam_from_cad * ((1 - t) * a + t * b));
      if (!px) return {};
      out.push_back(*px);
    }
  }
  return out;
}

}  // namespace plumbline::app
