#include "plumbline/geometry/camera.hpp"

#include <cmath>
#include <sstream>

namespace plumbline {

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& xy) const {
  Eigen::Vector2d d;
  DistortNormalized(xy.x(), xy.y(), &d.x(), &d.y());
  return d;
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& xy_distorted) const {
  if (!HasDistortion()) return xy_distorted;
  // Newton iteration on Distort(xy) = xy_distorted; fixed-point iteration alone converges slowly
  // near the image corners. The Jacobian is DistortNormalized's, differentiated by hand: the
  // numeric one cost four more Distort calls per step, and the synthetic renderer undistorts five
  // rays per pixel (a third of its time went here, profiled 2026-12-24).
  double x = xy_distorted.x(), y = xy_distorted.y();
  for (int it = 0; it < 20; ++it) {
    double xd, yd;
    DistortNormalized(x, y, &xd, &yd);
    const double fx_ = xd - xy_distorted.x(), fy_ = yd - xy_distorted.y();
    if (fx_ * fx_ + fy_ * fy_ < 1e-28) break;
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double radial_dr2 = k1 + r2 * (2 * k2 + r2 * 3 * k3);
    const double j00 = radial + 2 * x * x * radial_dr2 + 2 * p1 * y + 6 * p2 * x;
    const double j01 = 2 * x * y * radial_dr2 + 2 * p1 * x + 2 * p2 * y;
    const double j11 = radial + 2 * y * y * radial_dr2 + 6 * p1 * y + 2 * p2 * x;
    const double det = j00 * j11 - j01 * j01;  // the Jacobian is symmetric: j10 == j01
    if (!(std::abs(det) > 1e-300)) break;
    x -= (j11 * fx_ - j01 * fy_) / det;
    y -= (j00 * fy_ - j01 * fx_) / det;
  }
  return {x, y};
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
