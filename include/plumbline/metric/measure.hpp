// Metric measurement from two clicks on a registered keyframe (paper section 5.5).
//  - "plane" (beyond the paper): undistort both clicks, back-project them with the registered
//    pose onto the element's plane — a fitted plane of the as-built map when one matches the CAD
//    face the clicks fall on, else that CAD face — and take the 3D distance; one-sigma
//    uncertainty propagated from the click noise and the registration's uncertainty.
//  - "paper" (metric/paper_measure.hpp): pixel distance times the scale of the nearest detected
//    window (CAD height / pixel height).
#pragma once

#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct MeasureOptions {
  double click_sigma_px = 1.0;  // one-sigma click noise per axis
  // Registration one-sigma uncertainties; 0 = read them from the project's registration report.
  double scale_sigma_rel = 0, translation_sigma_m = 0;
  double min_cos_incidence = 0.1;  // rays flatter than this to the plane are refused

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct Measurement {
  bool ok = false;
  std::string error;
  std::string method;
  double distance_m = 0, sigma_m = 0;
  Eigen::Vector3d from_in_cad = Eigen::Vector3d::Zero(), to_in_cad = Eigen::Vector3d::Zero();
  std::string element;       // the element whose plane was used
  std::string plane_source;  // "fitted plane" or "CAD face"
};

// keyframe_index indexes project().map.keyframes.
Measurement MeasureOnPlane(const SpatialDatabase& db, std::size_t keyframe_index,
                           const Eigen::Vector2d& from_px, const Eigen::Vector2d& to_px,
                           const MeasureOptions& options = {});

}  // namespace plumbline
