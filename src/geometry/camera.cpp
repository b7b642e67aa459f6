#include "plumbline/geometry/camera.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/LU>

namespace plumbline {

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& xy) const {
  Eigen::Vector2d d;
  DistortNormalized(xy.x(), xy.y(), &d.x(), &d.y());
  return d;
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& xy_distorted) const {
  if (!HasDistortion()) return xy_distorted;
  // Newton iteration on Distort(xy) = xy_distorted with a numeric Jacobian; fixed-point iteration
  // alone converges slowly near the image corners.
  Eigen::Vector2d xy = xy_distorted;
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d f = Distort(xy) - xy_distorted;
    if (f.squaredNorm() < 1e-28) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) =
        (Distort(xy + Eigen::Vector2d(h, 0)) - Distort(xy - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) =
        (Distort(xy + Eigen::Vector2d(0, h)) - Distort(xy - Eigen::Vector2d(0, h))) / (2 * h);
    xy -= J.inverse() * f;
  }
  return xy;
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p_in_cam) const {
  if (!(p_in_cam.z() > 0)) return std::nullopt;
  Eigen::Vector2d px;
  PixelFromNormalized(p_in_cam.x() / p_in_cam.z(), p_in_cam.y() / p_in_cam.z(), &px.x(), &px.y());
  return px;
}

Eigen::Vector2d Camera::NormalizedFromPixel(const Eigen::Vector2d& pixel) const {
  return Undistort({(pixel.x() - cx) / fx, (pixel.y() - cy) / fy});
}

Eigen::Vector3d Camera::RayFromPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xy = NormalizedFromPixel(pixel);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

Eigen::Vector2d Camera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xy = NormalizedFromPixel(pixel);
  return {fx * xy.x() + cx, fy * xy.y() + cy};
}

bool Camera::IsInside(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width - 0.5 &&
         pixel.y() < height - 0.5;
}

std::string Camera::Validate() const {
  std::ostringstream s;
  if (width <= 0 || height <= 0)
    s << "image size " << width << "x" << height << " is not positive; ";
  if (!(fx > 0) || !(fy > 0)) s << "focal length (" << fx << ", " << fy << ") is not positive; ";
  for (double v : {fx, fy, cx, cy, k1, k2, p1, p2, k3})
    if (!std::isfinite(v)) {
      s << "a parameter is not finite; ";
      break;
    }
  std::string out = s.str();
  if (out.size() >= 2) out.resize(out.size() - 2);
  return out;
}

}  // namespace plumbline
