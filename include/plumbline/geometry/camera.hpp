// Pinhole camera with OpenCV-style distortion (k1 k2 p1 p2 k3), as cv::projectPoints models it:
//   normalised  (x, y) = (X/Z, Y/Z)
//   r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3
//   x_d = x radial + 2 p1 x y + p2 (r2 + 2 x^2)
//   y_d = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
//   pixel (u, v) = (fx x_d + cx, fy y_d + cy)
// Pixel coordinates: the centre of the top-left pixel is (0, 0) (OpenCV's convention). COLMAP puts
// it at (0.5, 0.5); the COLMAP reader and writer shift by 0.5 (docs/formats-slam.md).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace plumbline {

struct Camera {
  int id = 0;
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

  bool HasDistortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }

  // Ideal normalised image coordinates -> distorted normalised coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy) const;
  // Inverse of Distort by Newton iteration with the analytic Jacobian (converges for the mild
  // distortion of real lenses); accurate to ~1e-12 for |k| typical of drone cameras.
  Eigen::Vector2d Undistort(const Eigen::Vector2d& xy_distorted) const;

  // A point in the camera frame -> pixel (distorted). nullopt behind the camera (z <= 0).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_cam) const;
  // Pixel (distorted) -> ideal normalised coordinates (x, y) on the z = 1 plane.
  Eigen::Vector2d NormalizedFromPixel(const Eigen::Vector2d& pixel) const;
  // Pixel (distorted) -> unit-length ray direction in the camera frame.
  Eigen::Vector3d RayFromPixel(const Eigen::Vector2d& pixel) const;
  // Pixel (distorted) -> pixel of the same camera without distortion.
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;

  // Inside the image, with pixel centres at integers: [-0.5, width - 0.5) x [-0.5, height - 0.5).
  bool IsInside(const Eigen::Vector2d& pixel) const;

  // Empty when usable; otherwise what is wrong (non-positive size or focal length, ...).
  std::string Validate() const;

  // The distortion and intrinsics above for any scalar type (double, Ceres jets): ideal normalised
  // (x, y) -> distorted pixel (u, v). Distort and Project use it, and so do autodiff cost
  // functions.
  template <typename T>
  void PixelFromNormalized(const T& x, const T& y, T* u, T* v) const;
  template <typename T>
  void DistortNormalized(const T& x, const T& y, T* xd, T* yd) const;
};

// Implementation

template <typename T>
void Camera::DistortNormalized(const T& x, const T& y, T* xd, T* yd) const {
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (T(k1) + r2 * (T(k2) + r2 * T(k3)));
  *xd = x * radial + T(2 * p1) * x * y + T(p2) * (r2 + T(2) * x * x);
  *yd = y * radial + T(p1) * (r2 + T(2) * y * y) + T(2 * p2) * x * y;
}

template <typename T>
void Camera::PixelFromNormalized(const T& x, const T& y, T* u, T* v) const {
  T xd, yd;
  DistortNormalized(x, y, &xd, &yd);
  *u = T(fx) * xd + T(cx);
  *v = T(fy) * yd + T(cy);
}

}  // namespace plumbline
