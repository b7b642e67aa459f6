#include "mosaic_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace plumbline::texture_detail {
namespace {

std::string Extent(const Eigen::Vector2d& e) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f x %.0f px", e.x(), e.y());
  return buf;
}

// Why image i's transform is degenerate (not finite, squashed, reflected), or nullopt.
std::optional<std::string> Degenerate(const StitchedImage& image, size_t i,
                                      const MosaicCheckOptions& o) {
  const std::string which = "the stitcher's transform of image " + std::to_string(i + 1);
  if (!image.affine.allFinite()) return which + " is not finite";
  const Eigen::Matrix2d linear = image.affine.topLeftCorner<2, 2>();
  const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(linear).singularValues();
  char buf[160];
  if (s.y() < o.min_singular_value || s.x() > o.max_anisotropy * s.y()) {
    std::snprintf(buf, sizeof buf, " is degenerate (singular values %.3g and %.3g)", s.x(), s.y());
    return which + buf;
  }
  if (linear.determinant() < 0) return which + " mirrors the image";
  return std::nullopt;
}

}  // namespace

Eigen::Vector2d StitcherMosaicExtent(const std::vector<StitchedImage>& images,
                                     double compose_from_work) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const StitchedImage& image : images) {
    const Eigen::Matrix2d linear_t = image.affine.topLeftCorner<2, 2>().transpose();
    const Eigen::Vector2d t = image.affine.topRightCorner<2, 1>();
    for (double x : {0.0, image.size_px.x()})
      for (double y : {0.0, image.size_px.y()}) {
        const Eigen::Vector2d m = linear_t * (Eigen::Vector2d(x, y) - t);
        lo = lo.cwiseMin(m), hi = hi.cwiseMax(m);
      }
  }
  if (images.empty()) return Eigen::Vector2d::Zero();
  return compose_from_work * (hi - lo);
}

std::optional<std::string> CheckMosaicTransforms(const std::vector<StitchedImage>& images,
                                                 double compose_from_work,
                                                 const Eigen::Vector2d& geometric_px,
                                                 const MosaicCheckOptions& o) {
  for (size_t i = 0; i < images.size(); ++i)
    if (auto why = Degenerate(images[i], i, o)) return why;
  const Eigen::Vector2d stitched = StitcherMosaicExtent(images, compose_from_work);
  const std::string both = "the stitcher's transforms make the mosaic " + Extent(stitched) +
                           ", the registered poses " + Extent(geometric_px);
  if (!stitched.allFinite() || stitched.maxCoeff() > o.max_side_px)
    return both + ": beyond OpenCV's limit of " + std::to_string(o.max_side_px) + " px a side";
  const double f = o.max_extent_factor;
  for (int a = 0; a < 2; ++a)
    if (!(geometric_px[a] > 0) || !(stitched[a] <= f * geometric_px[a]) ||
        !(stitched[a] * f >= geometric_px[a])) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ": %s differ more than %gx", a == 0 ? "widths" : "heights", f);
      return both + buf;
    }
  return std::nullopt;
}

std::optional<std::string> CheckPanoramaSize(int cols, int rows, const MosaicCheckOptions& o) {
  if (cols <= o.max_side_px && rows <= o.max_side_px) return std::nullopt;
  return "cv::Stitcher's panorama is " + std::to_string(cols) + " x " + std::to_string(rows) +
         " px, beyond OpenCV's limit of " + std::to_string(o.max_side_px) + " px a side";
}

}  // namespace plumbline::texture_detail
