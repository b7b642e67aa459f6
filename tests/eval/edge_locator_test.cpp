// The window-edge locator on drawn images with known answers: straight steps at several slants
// and sub-pixel phases (area-filtered like the renderers' supersampling, with texture noise on the
// dark side), a bent step whose bend is known, a mortar-like second step beside the edge, and the
// wrong polarity.
#include "plumbline/eval/edge_locator.hpp"

#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

namespace plumbline {
namespace {

constexpr int kW = 160, kH = 160;

// Signed distance-like test: the pixel is bright where inside(x, y) (continuous coordinates,
// pixel centres at integers); each pixel averages 16 x 16 sub-samples (positions quantised to
// 1/16 px: the drawing's own error, up to 0.03 px), then noise is added on the dark side.
std::vector<float> Draw(const std::function<bool(double, double)>& bright, double noise = 0,
                        unsigned seed = 1) {
  std::vector<float> img(kW * kH);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      int n = 0;
      for (int sy = 0; sy < 16; ++sy)
        for (int sx = 0; sx < 16; ++sx)
          n += bright(x + (sx + 0.5) / 16 - 0.5, y + (sy + 0.5) / 16 - 0.5);
      const float v = 60 + 160 * n / 256.f;
      img[y * kW + x] = v + noise * u(rng) * (1 - n / 256.f);
    }
  return img;
}

GreyImageView View(const std::vector<float>& img) { return {img.data(), kW, kH, nullptr}; }

// A straight step through (cx, cy) with direction angle `angle` (radians, from +x), bright on the
// left of the direction.
struct Line {
  Eigen::Vector2d c, d;
  bool BrightAt(double x, double y) const {
    return (Eigen::Vector2d(x, y) - c).dot(Eigen::Vector2d(d.y(), -d.x())) > 0;
  }
};

TEST(EdgeLocator, StraightStepsAtAnySlantAndPhaseAreLocatedExactly) {
  // Without noise the drawing's quantisation is all that is left; with +-8 of texture noise on
  // the dark side (a step of 160: brick grain against a window frame) a little more.
  for (const auto& [noise, tolerance] : {std::pair{0.0, 0.05}, std::pair{8.0, 0.25}})
    for (double angle_deg : {90.0, 93.0, 60.0, 47.0, 30.0, 2.0, 0.0, -20.0}) {
      for (double phase : {0.0, 0.25, 0.5, 0.8}) {
        const double angle = angle_deg * M_PI / 180;
        const Line line{Eigen::Vector2d(80.3 + phase, 79.6 + phase),
                        Eigen::Vector2d(std::cos(angle), std::sin(angle))};
        const auto img = Draw([&](double x, double y) { return line.BrightAt(x, y); }, noise);
        // The expected segment is off the true line by 1.2 px: the locator finds where the edge is.
        const Eigen::Vector2d shift = 1.2 * Eigen::Vector2d(line.d.y(), -line.d.x());
        const EdgeFit fit = LocateStepEdge(View(img), line.c - 60 * line.d + shift,
                                           line.c + 60 * line.d + shift, true);
        ASSERT_TRUE(fit.ok) << angle_deg << " " << phase;
        EXPECT_LT(fit.max_residual_px, tolerance) << angle_deg << " " << phase;
        EXPECT_LT(fit.rms_residual_px, tolerance / 3) << angle_deg << " " << phase;
        // Every located crossing is on the drawn line.
        for (const auto& s : fit.samples) {
          const double dist = (s.point - line.c).dot(Eigen::Vector2d(line.d.y(), -line.d.x()));
          EXPECT_NEAR(dist, 0.0, tolerance) << angle_deg << " " << phase;
        }
        EXPECT_NEAR(fit.offset_px, 1.2,
                    0.1);  // the drawn edge is 1.2 px darkwards of the expected one
        EXPECT_GT(fit.counts.located, 45);
      }
    }
}

TEST(EdgeLocator, ReportsTheBendThatWasDrawn) {
  // A near-vertical edge bent at its middle: x = 80 + 0.05 (y - 80) + h * (1 - |y - 80| / 70).
  for (const auto& [noise, tolerance] : {std::pair{0.0, 0.06}, std::pair{8.0, 0.15}})
    for (double bend : {0.5, 1.0, 2.0}) {
      auto edge_x = [&](double y) {
        return 80.2 + 0.05 * (y - 80) + bend * std::max(0.0, 1 - std::abs(y - 80) / 70);
      };
      const auto img = Draw([&](double x, double y) { return x < edge_x(y); }, noise, 7);
      // Bright at the smaller x: the right of a downward segment (its left, (d.y, -d.x), is +x).
      const EdgeFit fit = LocateStepEdge(View(img), {edge_x(10) - bend / 2, 10},
                                         {edge_x(150) - bend / 2, 150}, false);
      ASSERT_TRUE(fit.ok) << bend;
      // The answer: the largest residual of a line fitted to the drawn edge on the same rows.
      std::vector<Eigen::Vector2d> drawn;
      for (const auto& s : fit.samples) drawn.emplace_back(edge_x(s.point.y()), s.point.y());
      Eigen::Vector2d p, d;
      double want_max = 0, want_rms = 0;
      FitLine(drawn, &p, &d, &want_max, &want_rms);
      EXPECT_GT(want_max, 0.35 * bend);  // a real bend to find
      // (The figure averages 5 scan lines: at the apex that rounds the drawn bend by < 0.03 px.)
      EXPECT_NEAR(fit.max_residual_px, want_max, tolerance) << bend << " noise " << noise;
      EXPECT_NEAR(fit.raw_max_residual_px, want_max, tolerance + 0.1) << bend << " noise " << noise;
      EXPECT_NEAR(fit.rms_residual_px, want_rms, tolerance / 4) << bend << " noise " << noise;
    }
}

TEST(EdgeLocator, RejectsAMortarJointBesideTheEdgeAndTheWrongPolarity) {
  // Frame (bright) left of x = 80.4; rows 40..79 have a 1.4 px grey joint right beside it.
  std::vector<float> img = Draw([](double x, double) { return x < 80.4; });
  const auto joint = Draw([](double x, double) { return x < 81.8; });
  for (int y = 40; y < 80; ++y)
    for (int x = 0; x < kW; ++x) img[y * kW + x] = 0.5f * (img[y * kW + x] + joint[y * kW + x]);
  const EdgeFit fit = LocateStepEdge(View(img), {80.4, 10}, {80.4, 150}, false);
  ASSERT_TRUE(fit.ok);
  EXPECT_GE(fit.counts.rival + fit.counts.spread, 36);
  EXPECT_LT(fit.max_residual_px, 0.1);  // the rows with the joint did not bend the line
  // The same edge expected the other way round (bright on the right): nothing located.
  const EdgeFit wrong = LocateStepEdge(View(img), {80.4, 10}, {80.4, 150}, true);
  EXPECT_FALSE(wrong.ok);
  EXPECT_GT(wrong.counts.wrong_polarity, 100);
}

TEST(EdgeLocator, UsesOnlyTheGivenScanLinesAndUnmaskedPixels) {
  const auto img = Draw([](double x, double) { return x < 70.5; });
  std::vector<std::uint8_t> valid(kW * kH, 1);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < kW; ++x) valid[y * kW + x] = 0;
  const GreyImageView masked{img.data(), kW, kH, valid.data()};
  const std::vector<int> lines = {20, 70, 71, 72, 90, 91, 92, 93, 94, 95, 96, 97, 120};
  const EdgeFit fit = LocateStepEdge(masked, {70.5, 0}, {70.5, 159}, false, {}, &lines);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.counts.located, 12);  // row 20 is masked
  EXPECT_EQ(fit.counts.masked, 1);
  for (const auto& s : fit.samples) EXPECT_NEAR(s.point.x(), 70.5, 0.02);
  EXPECT_THROW(LocateStepEdge(GreyImageView{}, {0, 0}, {1, 1}, true), std::logic_error);
}

}  // namespace
}  // namespace plumbline
