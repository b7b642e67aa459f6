// GUI tests: where a CAD point lands on the screen, through the 3D-view camera the state dump
// gives (column-major clip_from_cad and the viewport). Header-only.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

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

}  // namespace plumbline::app_test
