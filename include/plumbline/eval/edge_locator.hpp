// Sub-pixel location of a known straight step edge in an image, and its straightness (issue 7,
// item 3: "window edges straight within 1 px").
//
// Given where an edge is expected (a segment in the image) and which side is the brighter, the
// image is scanned across the edge one pixel row (near-vertical edges) or column (near-horizontal
// edges) at a time: no interpolation, so a pixel-area-filtered step is located exactly. Along a
// scan line the step is the centroid of the oriented intensity differences p[k] - p[k+1] of the
// contiguous peak nearest the expected crossing. A scan line is rejected when the peak is weak,
// has the wrong polarity (the darker side where the brighter should be), is not one step (a second
// step of the same sign within reach or merged into its flank, e.g. a mortar joint running beside
// a window frame), or
// touches a masked pixel. A line is fitted (total least squares) to the located crossings; the
// figures are the perpendicular residuals.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "plumbline/util/result.hpp"

namespace plumbline {

// A grey image (any range; thresholds below are in its units) and an optional mask.
struct GreyImageView {
  const float* pixels = nullptr;  // width * height, row-major
  int width = 0, height = 0;
  const std::uint8_t* valid = nullptr;  // nullptr or width * height: 0 = do not use this pixel
  float at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
  bool usable(int x, int y) const {
    return x >= 0 && y >= 0 && x < width && y < height &&
           (!valid || valid[static_cast<size_t>(y) * width + x]);
  }
};

struct EdgeLocatorOptions {
  double search_px = 3;     // the crossing is looked for this far either side of the expected line
  double end_margin = 0.1;  // fraction of the segment skipped at each end (corners)
  double min_end_margin_px = 6;
  int scan_step_px = 1;  // every n-th row / column
  double min_step = 30;  // smallest step (sum of the peak's differences), image units
  // A difference of either sign outside the peak, or a separate local maximum inside it, above
  // this fraction of the peak's largest difference rejects the scan line.
  double max_rival = 0.35;
  // The peak's spread (standard deviation of its differences, px) may exceed that of one
  // pixel-filtered step, sqrt(1/6 + slope^2 / 12), by this much; larger means two steps merged
  // (a mortar joint against the frame). Meant for sharp renders; infinity turns it off.
  double max_extra_spread_px = 0.15;
  // A step under this fraction of the edge's median step is another edge (the frame against a
  // mortar joint instead of brick) and is dropped in a second pass.
  double min_relative_step = 0.6;
  // The straightness figure is taken on crossings averaged over this many consecutive scan lines
  // (at least half of them located): pixel-scale texture beside the edge (brick grain) moves
  // single crossings by ~0.15 px, waviness and bends are longer than this.
  int smooth_lines = 5;
  int min_samples = 10;  // fewer located crossings: no figure for this edge

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// One located crossing: pixel coordinates (centres at integers) and the step's height.
struct EdgeSample {
  Eigen::Vector2d point;
  double step = 0;
  double along = 0;  // distance from the segment's start, px
};

// Scan lines that were considered and why some were dropped.
struct EdgeScanCounts {
  int lines = 0, masked = 0, weak = 0, wrong_polarity = 0, rival = 0, spread = 0, located = 0;
};

struct EdgeFit {
  bool ok = false;  // at least min_samples crossings
  std::vector<EdgeSample> samples;
  Eigen::Vector2d point = Eigen::Vector2d::Zero(),
                  direction = Eigen::Vector2d::UnitX();  // fitted line
  // Perpendicular distances from the fitted line: the largest after averaging over smooth_lines
  // scan lines (the straightness figure), and the largest and RMS of single crossings.
  double max_residual_px = 0, raw_max_residual_px = 0, rms_residual_px = 0;
  // Mean signed distance of the fitted line from the expected one over the samples (positive
  // towards the darker side): where the edge is, not how straight.
  double offset_px = 0;
  EdgeScanCounts counts;
};

// Locates the step along segment a -> b; `bright_left` says the brighter side is on the left of
// a -> b (image coordinates, y down: left of direction d is (d.y, -d.x)). Only scan lines in
// `only_lines` (row or column indices, sorted) are used when it is given, so that a second image
// can be measured on exactly the lines accepted in a first one (EdgeFit::samples' scan indices via
// ScanLineOf).
EdgeFit LocateStepEdge(const GreyImageView& image, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b, bool bright_left,
                       const EdgeLocatorOptions& options = {},
                       const std::vector<int>* only_lines = nullptr);

// The scan-line index (row for a near-vertical segment, column otherwise) of a sample.
int ScanLineOf(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const EdgeSample& sample);

// Total-least-squares line through points; residuals perpendicular. Returns the line's point and
// unit direction, and fills max / RMS residual.
void FitLine(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d* point,
             Eigen::Vector2d* direction, double* max_residual, double* rms_residual);

}  // namespace plumbline
