// Is a cv::Stitcher mosaic plausible? (issue 15 item 7). The stitcher's result depends on the CPU:
// on one Intel Xeon its transforms for a paper-site group put the panorama beyond 32,767 px and
// OpenCV's remap asserted. Before compositing, the mosaic the stitcher's transforms predict is
// compared with the one the registered poses predict for the plane; a group whose transforms are
// degenerate, or whose mosaic is far from the poses' or too large for OpenCV, is refused with both
// extents. Private to src/texture/; no OpenCV here, so that the check is a pure function.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace plumbline::texture_detail {

struct MosaicCheckOptions {
  // The stitcher's mosaic width and height must each lie within [1/f, f] times the poses'.
  double max_extent_factor = 4;
  // OpenCV's remap (inside the stitcher's warper and warpPerspective) needs sides below SHRT_MAX.
  int max_side_px = 32766;
  // Below this smallest singular value (pixels per pixel), or with singular values this far apart,
  // an image's transform is degenerate: the stitcher squashed the image to a line or a point.
  double min_singular_value = 1e-3;
  double max_anisotropy = 20;
};

// One image's transform as cv::Stitcher (SCANS mode) estimates it: `affine` is the camera's R
// (CameraParams::R, an affine 3x3 with last row 0 0 1) at the registration resolution, where the
// image is size_px. AffineWarper maps image pixel p to the mosaic pixel L^T (p - t), L the linear
// part and t the translation of `affine` (checked against AffineWarper::warpRoi and composed
// panoramas: tests/texture/mosaic_check_test.cpp, docs/reliability.md).
struct StitchedImage {
  Eigen::Matrix3d affine = Eigen::Matrix3d::Identity();
  Eigen::Vector2d size_px = Eigen::Vector2d::Zero();
};

// The mosaic's width and height at the compositing resolution: the union of the images' warped
// rectangles (their corners through L^T (p - t)), times compose_from_work (the compositing scale
// over the registration scale).
Eigen::Vector2d StitcherMosaicExtent(const std::vector<StitchedImage>& images,
                                     double compose_from_work);

// Nullopt when the stitcher's transforms are plausible against geometric_px (the mosaic's width
// and height the registered poses predict, pixels at the compositing resolution), else why not,
// with both extents.
std::optional<std::string> CheckMosaicTransforms(const std::vector<StitchedImage>& images,
                                                 double compose_from_work,
                                                 const Eigen::Vector2d& geometric_px,
                                                 const MosaicCheckOptions& options = {});

// Nullopt when a composed panorama of cols x rows fits OpenCV's limit, else why not.
std::optional<std::string> CheckPanoramaSize(int cols, int rows,
                                             const MosaicCheckOptions& options = {});

}  // namespace plumbline::texture_detail
