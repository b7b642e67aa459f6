// Plane-method measurement (issue 5 item 3) against ground truth: each window's four edges are
// measured from clicks on its as-built corners (true projections plus click noise) in the
// top-ranked view. Tiny site in CI; the paper site (the paper's 15 south-facade windows, 60
// distances) when PLUMBLINE_PAPER_SITE is set.
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/paper_measure.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "../common/registered_site.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline {
namespace {

struct Errors {
  int distances = 0;
  double sum_sq = 0, max_abs = 0, mean_sigma = 0;
  double mse_cm2() const { return distances ? 1e4 * sum_sq / distances : 0; }
};

Errors MeasureWindows(const testing::RegisteredSite& s, double click_noise_px,
                      const std::string& prefix, int max_windows,
                      const std::string& method = "plane") {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0, 1);
  Errors e;
  int windows = 0;
  for (const SiteWindowTruth& w : s.site.windows) {
    if (w.element.rfind(prefix, 0) != 0 || windows >= max_windows) continue;
    const QueryResult q = QueryElement(*s.db, w.element);
    if (!q.ok || q.views.empty() || !q.views[0].whole) continue;
    const size_t k = static_cast<size_t>(q.views[0].keyframe);
    std::array<Eigen::Vector2d, 4> px;
    for (int i = 0; i < 4; ++i)
      px[i] = *s.site.camera.Project(s.site.keyframes[k].cam_from_cad * w.asbuilt_corners[i]) +
              click_noise_px * Eigen::Vector2d(noise(rng), noise(rng));
    ++windows;
    GrayImage image;
    if (method == "paper") image = *LoadGrayImage(s.db->ImagePath(k));
    // Top and bottom widths, left and right heights, as in the paper's experiment.
    const std::array<std::pair<int, int>, 4> edges = {{{0, 1}, {3, 2}, {0, 3}, {1, 2}}};
    for (int i = 0; i < 4; ++i) {
      const Measurement m =
          method == "plane"
              ? MeasureOnPlane(*s.db, k, px[edges[i].first], px[edges[i].second])
              : MeasurePaper(*s.db, k, image, px[edges[i].first], px[edges[i].second]);
      EXPECT_TRUE(m.ok) << m.error;
      if (!m.ok) continue;
      const double truth = i < 2 ? w.asbuilt_width_m : w.asbuilt_height_m;
      const double err = m.distance_m - truth;
      e.sum_sq += err * err;
      e.max_abs = std::max(e.max_abs, std::abs(err));
      e.mean_sigma += m.sigma_m;
      ++e.distances;
    }
  }
  if (e.distances) e.mean_sigma /= e.distances;
  return e;
}

const testing::RegisteredSite& Tiny() {
  static auto t = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  return *t;
}

TEST(MeasurePlane, ExactClicksGiveTheAsBuiltSize) {
  const Errors e = MeasureWindows(Tiny(), 0.0, "IfcWindow", 100);
  std::printf("tiny, exact clicks: %d distances, MSE %.3f cm^2, max error %.2f cm\n", e.distances,
              e.mse_cm2(), 100 * e.max_abs);
  ASSERT_GE(e.distances, 16);
  EXPECT_LT(e.max_abs, 0.01);  // only the registration is between the clicks and the truth
}

TEST(MeasurePlane, OnePixelClickNoiseOnTheTinySite) {
  // 640x360 at f = 500: a pixel is 1.2-2 cm on the facade, so this is a loose bound; the paper
  // preset (1920x1080, f = 1500) carries the 1 cm^2 target.
  const Errors e = MeasureWindows(Tiny(), 1.0, "IfcWindow", 100);
  std::printf("tiny, 1 px clicks: %d distances, MSE %.3f cm^2, max %.2f cm, mean sigma %.2f cm\n",
              e.distances, e.mse_cm2(), 100 * e.max_abs, 100 * e.mean_sigma);
  EXPECT_LT(e.mse_cm2(), 10.0);
  // The propagated sigma is of the size of the errors.
  EXPECT_GT(e.mean_sigma, 0.3 * std::sqrt(e.sum_sq / e.distances));
  EXPECT_LT(e.mean_sigma, 3.0 * std::sqrt(e.sum_sq / e.distances));
}

TEST(MeasurePlane, PaperSiteFifteenWindows) {
  const char* dir = std::getenv("PLUMBLINE_PAPER_SITE");
  if (!dir) GTEST_SKIP() << "set PLUMBLINE_PAPER_SITE to a generated paper site to measure";
  const auto s = testing::RegisterSite(dir, true);
  const Errors e = MeasureWindows(*s, 1.0, "IfcWindow_S", 15);
  std::printf(
      "paper site, 1 px clicks: %d distances, MSE %.3f cm^2, max %.2f cm, mean sigma %.2f cm\n",
      e.distances, e.mse_cm2(), 100 * e.max_abs, 100 * e.mean_sigma);
  EXPECT_EQ(e.distances, 60);
  EXPECT_LE(e.mse_cm2(), 1.0);
  const Errors paper = MeasureWindows(*s, 1.0, "IfcWindow_S", 15, "paper");
  std::printf(
      "paper site, 1 px clicks, the paper's method: %d distances, MSE %.3f cm^2, max %.2f cm\n",
      paper.distances, paper.mse_cm2(), 100 * paper.max_abs);
  EXPECT_EQ(paper.distances, 60);
  EXPECT_GT(paper.mse_cm2(), e.mse_cm2());
}

TEST(MeasurePaper, ScaleFromTheNearestDetectedWindow) {
  // Frontal-ish views of windows built 2.01 x 1.83 m, designed 1.83 x 1.83: the paper's method
  // scales by the design height, so heights come out right and widths near the built width.
  const Errors e = MeasureWindows(Tiny(), 0.0, "IfcWindow", 100, "paper");
  std::printf("tiny, exact clicks, the paper's method: %d distances, MSE %.3f cm^2, max %.2f cm\n",
              e.distances, e.mse_cm2(), 100 * e.max_abs);
  ASSERT_GE(e.distances, 16);
  EXPECT_LT(e.max_abs, 0.15);  // perspective and distortion, uncorrected by design
}

TEST(MeasurePaper, NoWindowInTheImageIsAnError) {
  const auto& s = Tiny();
  GrayImage sky;
  sky.width = s.site.camera.width;
  sky.height = s.site.camera.height;
  sky.pixels.assign(static_cast<size_t>(sky.width) * sky.height, 180.f);
  const Measurement m = MeasurePaper(*s.db, 0, sky, {100, 100}, {200, 100});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("no window detected"), std::string::npos) << m.error;
}

TEST(MeasurePlane, BadClicksAreErrors) {
  const auto& s = Tiny();
  const Camera& cam = s.site.camera;
  Measurement m = MeasureOnPlane(*s.db, 0, {-5, 10}, {100, 100});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("outside"), std::string::npos);
  m = MeasureOnPlane(*s.db, 0, {100, 100}, {100, 100});
  EXPECT_FALSE(m.ok);
  m = MeasureOnPlane(*s.db, 99999, {100, 100}, {200, 100});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("out of range"), std::string::npos);
  // Both clicks in the sky (top left of keyframe 0 shows sky): no plane to measure on.
  m = MeasureOnPlane(*s.db, 0, {5, 5}, {40, 5});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("does not see a plane"), std::string::npos) << m.error;
  (void)cam;
}

}  // namespace
}  // namespace plumbline
