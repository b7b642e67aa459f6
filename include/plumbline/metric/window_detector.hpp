// Window detection on a keyframe (paper section 5.5): binarisation, Suzuki contours
// (cv::findContours), Douglas-Peucker (cv::approxPolyDP), quadrilateral and area filters.
// OpenCV stays in src/metric/.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct WindowDetectorOptions {
  double min_area_fraction = 0.002;  // of the image area
  double max_area_fraction = 0.5;
  double approx_epsilon_fraction = 0.02;       // Douglas-Peucker epsilon, of the contour perimeter
  double min_convexity = 0.9;                  // contour area / hull area
  double max_corner_angle_deviation_deg = 25;  // corners near 90 degrees (in the image)
  // Binarisation ladder: the image is thresholded at every level in [min, max] (grey 0..255) and
  // the outline of each bright component at each level is a candidate frame.
  int threshold_min = 70;
  int threshold_max = 220;
  int threshold_step = 6;
  double blur_sigma_px = 0.8;  // Gaussian pre-blur against texture noise; 0 = none
  // A frame is a bright ring around the dark glass: its largest hole covers this much of its area
  // and holds no bright island larger than max_island_fraction of the hole.
  double min_hole_fraction = 0.35;
  double max_hole_fraction = 0.97;
  double max_island_fraction = 0.05;
  double max_aspect_ratio = 3.0;  // longer over shorter side, in the image
  int border_margin_px = 0;       // outlines touching pixels this close to the border are cut by it
  // Candidates found at several levels are the same frame when every corner is within this
  // fraction of the quad's size; min_levels of them make a detection.
  double merge_tolerance_fraction = 0.04;
  int min_levels = 2;
  // Corner refinement: intersect lines fitted to this fraction of each side next to the corner.
  bool refine_corners = true;
  double refine_side_fraction = 0.3;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct DetectedWindow {
  // Image corners (distorted pixels), ordered top-left, top-right, bottom-right, bottom-left.
  std::array<Eigen::Vector2d, 4> corners;
  double area_px = 0;
  double height_px = 0;  // mean of the left and right edge lengths
  double width_px = 0;   // mean of the top and bottom edge lengths
};

std::vector<DetectedWindow> DetectWindows(const GrayImage& image,
                                          const WindowDetectorOptions& options = {});

// The detection that is a CAD window whose outline (TL, TR, BR, BL, distorted pixels) was
// reprojected into the image: the nearest whose centre is within centre_fraction of the outline's
// diagonal from the outline's centre and whose area is within [1/area_ratio, area_ratio] of the
// outline's; null when none is. As-built windows may differ from the design by ~10 % in width,
// which the tolerances leave room for; a neighbouring window is a full bay away. Used by inspect,
// the keyframe check and re-localisation alike.
const DetectedWindow* MatchOutline(const std::vector<DetectedWindow>& detections,
                                   const std::array<Eigen::Vector2d, 4>& outline,
                                   double centre_fraction, double area_ratio);
// Whether one detected quadrilateral matches the outline by that rule.
bool OutlineMatches(const std::array<Eigen::Vector2d, 4>& detected,
                    const std::array<Eigen::Vector2d, 4>& outline, double centre_fraction,
                    double area_ratio);

}  // namespace plumbline
