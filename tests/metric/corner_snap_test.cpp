// The magnifier's corner snap (cv::cornerSubPix) against known corners: a drawn frame corner, the
// as-built window corners of the tiny site (projected with the true poses), and refusals.
#include "plumbline/metric/corner_snap.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plumbline/inputs/site.hpp"

namespace plumbline {
namespace {

// A bright square on a dark background with its top-left corner at (cx, cy), anti-aliased by
// area coverage so that the corner is at a sub-pixel position.
GrayImage Square(double cx, double cy) {
  GrayImage g;
  g.width = 80, g.height = 60;
  g.pixels.resize(g.width * g.height);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      // Pixel (x, y) covers [x - 0.5, x + 0.5]; coverage of [cx, inf) x [cy, inf).
      const double fx = std::clamp(x + 0.5 - cx, 0.0, 1.0), fy = std::clamp(y + 0.5 - cy, 0.0, 1.0);
      g.pixels[y * g.width + x] = static_cast<float>(40 + 160 * fx * fy);
    }
  return g;
}

TEST(CornerSnap, FindsASubPixelCorner) {
  const GrayImage g = Square(30.3, 20.7);
  for (const Eigen::Vector2d& click :
       {Eigen::Vector2d(32, 22), Eigen::Vector2d(28.5, 19), Eigen::Vector2d(30, 21)}) {
    const CornerSnap s = SnapCorner(g, click);
    ASSERT_TRUE(s.ok) << s.error;
    EXPECT_NEAR(s.pixel.x(), 30.3, 0.2);  // cornerSubPix has a ~0.16 px bias on a sharp step
    EXPECT_NEAR(s.pixel.y(), 20.7, 0.2);
  }
}

TEST(CornerSnap, RefusesEdgesFlatAreasAndTheBorder) {
  const GrayImage g = Square(30.3, 20.7);
  EXPECT_FALSE(SnapCorner(g, {60, 40}).ok);    // inside the square: flat
  EXPECT_FALSE(SnapCorner(g, {50, 20.7}).ok);  // on the top edge, far from the corner
  EXPECT_FALSE(SnapCorner(g, {2, 2}).ok);      // window leaves the image
  EXPECT_FALSE(SnapCorner(g, {-5, 10}).ok);
  EXPECT_FALSE(SnapCorner(g, {std::nan(""), 10}).ok);
}

// On rendered keyframes: clicks 1.5 px off the true (distorted) projections of the as-built
// window corners. With the detector's windows the snap lands on the frame's corner; cornerSubPix
// alone is pulled to brick joints as often as not (measured, printed, not asserted beyond "it
// answers": docs/metric.md).
TEST(CornerSnap, SnapsTinySiteWindowCorners) {
  auto site = LoadSite(TINY_SITE);
  ASSERT_TRUE(site.ok()) << site.error().message;
  int detected = 0, snapped = 0, subpix_snapped = 0;
  double worst = 0, sum_sq = 0, subpix_sum = 0;
  for (std::size_t k = 0; k < site->keyframes.size(); k += 2) {
    auto image = LoadGrayImage(site->dir / site->keyframes[k].image);
    ASSERT_TRUE(image.ok()) << image.error().message;
    const std::vector<DetectedWindow> windows = DetectWindows(*image);
    for (const SiteWindowTruth& w : site->windows)
      for (const Eigen::Vector3d& corner : w.asbuilt_corners) {
        const auto px = site->camera.Project(site->keyframes[k].cam_from_cad * corner);
        if (!px || !image->Contains(px->x(), px->y(), 12)) continue;
        const Eigen::Vector2d click = *px + Eigen::Vector2d(1.5, -1.5);
        const CornerSnap alone = SnapCorner(*image, click);
        if (alone.ok) ++subpix_snapped, subpix_sum += (alone.pixel - *px).norm();
        const CornerSnap s = SnapCorner(*image, click, {}, &windows);
        // Only corners of windows the detector found whole count for the detected snap.
        if (!s.ok || s.source != "detected window corner") continue;
        ++snapped;
        const double e = (s.pixel - *px).norm();
        worst = std::max(worst, e);
        sum_sq += e * e;
      }
    detected += 4 * static_cast<int>(windows.size());
  }
  const double rms = std::sqrt(sum_sq / std::max(1, snapped));
  std::printf(
      "detected corners %d, clicks snapped to them %d: RMS %.3f px, worst %.3f px; cornerSubPix "
      "alone: "
      "%d snapped, mean error %.3f px (the click was 2.12 px off)\n",
      detected, snapped, rms, worst, subpix_snapped, subpix_sum / std::max(1, subpix_snapped));
  ASSERT_GT(snapped, 40);
  EXPECT_GE(snapped, detected * 9 / 10);
  EXPECT_LT(rms, 0.7);
  EXPECT_LT(worst, 2.0);
  EXPECT_GT(subpix_snapped, 0);
}

}  // namespace
}  // namespace plumbline
