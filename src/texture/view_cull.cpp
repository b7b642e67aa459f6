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

// Over the hull of corners: the largest (centre - p) . outward (linear in p, so at a corner) and
// a lower bound on |centre - p| (the distance to the corners' bounding box).
struct Facing {
  double h_max = -std::numeric_limits<double>::infinity();
  double d_min = 0;
};

Facing FacingOf(const KeyframeView& view, std::span<const Eigen::Vector3d> corners,
                const Eigen::Vector3d& outward) {
  Facing f;
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : corners) {
    f.h_max = std::max(f.h_max, (view.centre - p).dot(outward));
    box.extend(p);
  }
  f.d_min = std::sqrt(box.squaredExteriorDistance(view.centre));
  return f;
}

// Facing within cos_limit somewhere on the hull: cos <= h_max / d_min.
bool MayFace(const Facing& f, double cos_limit) {
  if (cos_limit < 0) return true;
  if (f.h_max <= 0) return false;  // cos <= 0 everywhere: no positive score
  // Padded by a part in a million against rounding in ViewScore's own arithmetic.
  return f.h_max * (1 + 1e-6) + 1e-9 >= cos_limit * f.d_min;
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
  return MayFace(FacingOf(view, corners, outward), cos_limit) && MayProject(view, bounds, corners);
}

double ScoreBound(const KeyframeView& view, std::span<const Eigen::Vector3d> corners,
                  const Eigen::Vector3d& outward, double focal) {
  const Facing f = FacingOf(view, corners, outward);
  if (f.h_max <= 0) return 0;
  if (f.d_min <= 0) return std::numeric_limits<double>::infinity();
  const double cos_max = std::min(1.0, f.h_max / f.d_min);
  // Padded by a part in a million against rounding in ViewScore's own arithmetic.
  return focal * cos_max * cos_max / f.d_min * (1 + 1e-6);
}

}  // namespace plumbline::texture_detail
