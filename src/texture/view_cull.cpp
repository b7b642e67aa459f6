#include "view_cull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace plumbline::texture_detail {

NormalizedBounds NormalizedBoundsOf(const Camera& camera, double margin_px) {
  const double grow = std::max(0.0, -margin_px);
  const double u0 = -0.5 - grow, v0 = -0.5 - grow;
  const double u1 = camera.width - 0.5 + grow, v1 = camera.height - 0.5 + grow;
  // 64 points a side: the undistorted border between two samples bulges by far less than the
  // padding below for any lens the projector accepts.
  constexpr int kSamples = 64;
  NormalizedBounds b{
      std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  auto add = [&](double u, double v) {
    const Eigen::Vector2d xy = camera.NormalizedFromPixel(Eigen::Vector2d(u, v));
    b.x_min = std::min(b.x_min, xy.x());
    b.x_max = std::max(b.x_max, xy.x());
    b.y_min = std::min(b.y_min, xy.y());
    b.y_max = std::max(b.y_max, xy.y());
  };
  for (int s = 0; s <= kSamples; ++s) {
    const double a = static_cast<double>(s) / kSamples;
    add(u0 + a * (u1 - u0), v0);
    add(u0 + a * (u1 - u0), v1);
    add(u0, v0 + a * (v1 - v0));
    add(u1, v0 + a * (v1 - v0));
  }
  const double pad_x = 0.02 * (b.x_max - b.x_min), pad_y = 0.02 * (b.y_max - b.y_min);
  b.x_min -= pad_x;
  b.x_max += pad_x;
  b.y_min -= pad_y;
  b.y_max += pad_y;
  return b;
}

namespace {

// Facing: (centre - p) . outward is linear in p, so its largest value over the hull is at a
// corner; |centre - p| is at least the distance to the corners' bounding box.
bool MayFace(const KeyframeView& view, std::span<const Eigen::Vector3d> corners,
             const Eigen::Vector3d& outward, double cos_limit) {
  double h_max = -std::numeric_limits<double>::infinity();
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : corners) {
    h_max = std::max(h_max, (view.centre - p).dot(outward));
    box.extend(p);
  }
  if (cos_limit < 0) return true;
  if (h_max <= 0) return false;  // cos <= 0 everywhere: no positive score
  const double d_min = std::sqrt(box.squaredExteriorDistance(view.centre));
  // Padded by a part in a million against rounding in ViewScore's own arithmetic.
  return h_max * (1 + 1e-6) + 1e-9 >= cos_limit * d_min;
}

// In the image: every corner behind the camera, or every corner beyond one side of the bounds,
// puts the whole hull outside (a convex set in front of the camera projects to a convex set).
bool MayProject(const KeyframeView& view, const NormalizedBounds& b,
                std::span<const Eigen::Vector3d> corners) {
  int behind = 0, left = 0, right = 0, above = 0, below = 0;
  for (const Eigen::Vector3d& p : corners) {
    const Eigen::Vector3d q = view.InCamera(p);
    if (q.z() <= 1e-6) {
      ++behind;
      continue;
    }
    const double x = q.x() / q.z(), y = q.y() / q.z();
    left += x < b.x_min;
    right += x > b.x_max;
    above += y < b.y_min;
    below += y > b.y_max;
  }
  const int n = static_cast<int>(corners.size());
  if (behind == n) return false;
  if (behind > 0) return true;  // the hull reaches behind the camera: unbounded in the image
  return left < n && right < n && above < n && below < n;
}

}  // namespace

bool MaySee(const KeyframeView& view, const NormalizedBounds& bounds,
            std::span<const Eigen::Vector3d> corners, const Eigen::Vector3d& outward,
            double cos_limit) {
  return MayFace(view, corners, outward, cos_limit) && MayProject(view, bounds, corners);
}

double ScoreBound(const KeyframeView& view, std::span<const Eigen::Vector3d> corners,
                  const Eigen::Vector3d& outward, double focal) {
  double h_max = -std::numeric_limits<double>::infinity();
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : corners) {
    h_max = std::max(h_max, (view.centre - p).dot(outward));
    box.extend(p);
  }
  if (h_max <= 0) return 0;
  const double d_min = std::sqrt(box.squaredExteriorDistance(view.centre));
  if (d_min <= 0) return std::numeric_limits<double>::infinity();
  const double cos_max = std::min(1.0, h_max / d_min);
  // Padded by a part in a million against rounding in ViewScore's own arithmetic.
  return focal * cos_max * cos_max / d_min * (1 + 1e-6);
}

}  // namespace plumbline::texture_detail
