// GUI tests: where a CAD point lands on the screen, through the 3D-view camera the state dump
// gives (column-major clip_from_cad and the viewport), and how near a pixel is to a colour.
// Header-only.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace plumbline::app_test {

inline Eigen::Vector2d ScreenOf(const nlohmann::json& camera, const Eigen::Vector3d& p) {
  Eigen::Matrix4d clip_from_cad;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      clip_from_cad(r, c) = camera["clip_from_cad"][4 * c + r].get<double>();
  const Eigen::Vector4d clip = clip_from_cad * p.homogeneous();
  const nlohmann::json& vp = camera["viewport"];
  const double x = vp[0].get<double>() + 0.5 * (clip.x() / clip.w() + 1) * vp[2].get<double>();
  const double y = vp[1].get<double>() + 0.5 * (1 - clip.y() / clip.w()) * vp[3].get<double>();
  return {x, y};
}

// How far the screenshot's pixel at `at` is from a shade of `rgb` (0-1), in 0-255 units: the
// model is lit (colour times one factor), so the pixel is compared with its best-fitting shade. A
// point off the screenshot is as far as can be (a failure, not a read out of range).
inline double ShadeDistance(const cv::Mat& bgr, const Eigen::Vector2d& at,
                            const nlohmann::json& rgb) {
  const int x = static_cast<int>(at.x()), y = static_cast<int>(at.y());
  if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) return 1e9;
  const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
  const Eigen::Vector3d got(p[2], p[1], p[0]);
  const Eigen::Vector3d want(rgb[0].get<double>(), rgb[1].get<double>(), rgb[2].get<double>());
  const double k = got.dot(want) / want.squaredNorm();
  return (got - k * want).norm();
}

}  // namespace plumbline::app_test
