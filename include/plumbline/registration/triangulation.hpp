// Two-view triangulation of a matched pixel pair in the SLAM frame (paper section 5.2), with the
// checks a user needs: both depths positive, enough parallax.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct TriangulationOptions {
  double min_parallax_deg = 1.0;  // rays closer to parallel than this fix depth poorly

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct Triangulated {
  bool ok = false;
  std::string message;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  double parallax_deg = 0;
  Eigen::Vector2d reprojection_error_px = Eigen::Vector2d::Zero();  // in image 0 and image 1
};

// Linear (DLT) triangulation of pixel0 in view 0 and pixel1 in view 1 (distorted pixels,
// undistorted here), poses cam_from_world.
Triangulated TriangulateTwoView(const Camera& camera, const Rigid3d& cam0_from_world,
                                const Eigen::Vector2d& pixel0, const Rigid3d& cam1_from_world,
                                const Eigen::Vector2d& pixel1,
                                const TriangulationOptions& options = {});
// The same with a camera per view (keyframes of different cameras).
Triangulated TriangulateTwoView(const Camera& camera0, const Rigid3d& cam0_from_world,
                                const Eigen::Vector2d& pixel0, const Camera& camera1,
                                const Rigid3d& cam1_from_world, const Eigen::Vector2d& pixel1,
                                const TriangulationOptions& options = {});

}  // namespace plumbline
