// The first keyframe's pose in the CAD frame from four clicked 3D-2D correspondences (paper 5.1):
// P3P on three of them, the fourth choosing among the solutions, then a least-squares refinement
// of the reprojection error over all four.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct PoseFromFourOptions {
  // The best P3P hypothesis must reproject the held-out point within this (pixels) to be accepted.
  double max_fourth_point_error_px = 25.0;
  int refine_iterations = 20;  // Gauss-Newton / Levenberg-Marquardt steps on all four points

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct PoseFromFourReport {
  bool success = false;
  std::string message;                   // why it failed, for the user
  Rigid3d cam_from_cad;                  // refined
  int p3p_solutions = 0;                 // hypotheses considered (all triplets)
  double fourth_point_error_px = 0;      // of the chosen hypothesis, before refinement
  std::array<double, 4> residuals_px{};  // after refinement
  double rms_px = 0;
};

// `pixels` are distorted image pixels (as clicked); they are undistorted with `camera` first.
// Fails (success = false, a message) on coincident or collinear points, points behind the camera,
// or when no hypothesis explains the fourth point.
PoseFromFourReport EstimatePoseFromFour(const Camera& camera,
                                        const std::array<Eigen::Vector2d, 4>& pixels,
                                        const std::array<Eigen::Vector3d, 4>& points_in_cad,
                                        const PoseFromFourOptions& options = {});

}  // namespace plumbline
