// Projection of CAD points into a keyframe image through the lens distortion, guarded so that
// points far outside the field of view cannot fold back into the image (a polynomial distortion
// model is only valid over the image it was calibrated on).
#pragma once

#include <algorithm>
#include <optional>

#include <Eigen/Core>

#include "plumbline/geometry/camera.hpp"

namespace plumbline {

class ImageProjector {
 public:
  explicit ImageProjector(const Camera& camera) : camera_(camera) {
    // The largest undistorted radius the image reaches (its corners), with some slack.
    double r2 = 0;
    for (double u : {-0.5, camera.width - 0.5})
      for (double v : {-0.5, camera.height - 0.5})
        r2 = std::max(r2, camera.NormalizedFromPixel(Eigen::Vector2d(u, v)).squaredNorm());
    max_r2_ = 1.2 * r2;
  }

  // Distorted pixel of a camera-frame point, or nullopt when it is behind the camera, outside the
  // field of view, or not at least margin_px inside the image.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_cam, double margin_px) const {
    if (p_in_cam.z() <= 1e-6) return std::nullopt;
    const double x = p_in_cam.x() / p_in_cam.z(), y = p_in_cam.y() / p_in_cam.z();
    if (x * x + y * y > max_r2_) return std::nullopt;
    double u, v;
    camera_.PixelFromNormalized(x, y, &u, &v);
    if (u < margin_px - 0.5 || v < margin_px - 0.5 || u > camera_.width - 0.5 - margin_px ||
        v > camera_.height - 0.5 - margin_px)
      return std::nullopt;
    return Eigen::Vector2d(u, v);
  }

  const Camera& camera() const { return camera_; }

 private:
  const Camera& camera_;
  double max_r2_ = 0;
};

}  // namespace plumbline
