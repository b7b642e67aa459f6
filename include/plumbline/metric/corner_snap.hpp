// Sub-pixel corner snap of a click (issue 5 item 3, the magnifier's snap). First choice: a corner
// of a window the detector found (metric/window_detector.hpp; its corners are intersections of
// lines fitted to the frame's sides) within reach of the click. Otherwise cv::cornerSubPix moves
// the click to the point where the image gradients in a small window around it are orthogonal to
// the vectors from it. On a textured wall (brick joints) that point is often a joint's corner
// rather than the frame's, which is why detected corners come first (docs/metric.md has the
// figures). Refused when there is no corner there (the structure tensor has one weak direction:
// an edge, or flat) or when the snap would move the click further than max_shift_px.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/metric/window_detector.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct CornerSnapOptions {
  int half_window_px = 5;  // cornerSubPix's winSize: an 11 x 11 window
  double max_shift_px = 4;
  double blur_sigma_px = 0;  // optional Gaussian pre-blur for cornerSubPix       // a snap further
                             // than this is refused
  // The structure tensor's smaller eigenvalue, per pixel of the window, over (grey level)^2: below
  // this the window holds an edge or nothing, not a corner.
  double min_corner_strength = 20;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct CornerSnap {
  bool ok = false;
  std::string error;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // the snapped position (distorted pixels)
  double shift_px = 0;
  std::string source;  // "detected window corner" or "cornerSubPix"
};

// `windows`: the detector's windows on this image, or null to use cornerSubPix alone.
CornerSnap SnapCorner(const GrayImage& image, const Eigen::Vector2d& click,
                      const CornerSnapOptions& options = {},
                      const std::vector<DetectedWindow>* windows = nullptr);

}  // namespace plumbline
