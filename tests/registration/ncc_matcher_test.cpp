#include "plumbline/registration/ncc_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace plumbline {
namespace {

Camera TestCamera() {
  Camera c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 300;
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}

// A fronto-parallel textured plane at depth z, seen by a camera translated by tx along x:
// image1(u, v) = image0(u + fx * tx / z, v). Texture: smooth random blobs.
GrayImage Texture(int w, int h, double shift, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 4>> blobs;
  for (int i = 0; i < 2500; ++i)
    blobs.push_back({u(rng) * (w + 200) - 100, u(rng) * h, 1.2 + 3 * u(rng), u(rng) * 160 - 80});
  GrayImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double v = 128;
      for (const auto& b : blobs) {
        const double dx = x + shift - b[0], dy = y - b[1];
        if (std::abs(dx) > 4 * b[2] || std::abs(dy) > 4 * b[2]) continue;
        v += b[3] * std::exp(-(dx * dx + dy * dy) / (2 * b[2] * b[2]));
      }
      img.pixels[y * w + x] = static_cast<float>(std::clamp(v, 0.0, 255.0));
    }
  return img;
}

TEST(NccMatcher, FindsTheSubpixelShiftAlongTheEpipolarLine) {
  const Camera cam = TestCamera();
  const double z = 5.0, tx = -0.3;            // camera 1 is 0.3 m to the right
  const double disparity = cam.fx * -tx / z;  // 18 px
  const double frac = 0.37;                   // make the shift sub-pixel
  const GrayImage i0 = Texture(cam.width, cam.height, 0, 1);
  const GrayImage i1 = Texture(cam.width, cam.height, disparity + frac, 1);
  // x1 = x0 - (disparity + frac): the plane is at a depth that gives exactly that disparity.
  const Rigid3d cam1_from_cam0(Eigen::Quaterniond::Identity(),
                               {tx * (disparity + frac) / disparity, 0, 0});
  // The pipeline narrows the search to depths of map points near the click; so does the test.
  NccOptions o;
  o.min_depth = z / 2;
  o.max_depth = 2 * z;
  int good = 0;
  double sum_sq = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d p0(60 + 9 * k, 60 + 5 * k);
    const NccMatch m = MatchAlongEpipolar(i0, i1, cam, cam1_from_cam0, p0, o);
    if (!m.ok) {
      std::printf("k %d: %s\n", k, m.message.c_str());
      continue;
    }
    ++good;
    const Eigen::Vector2d err = m.pixel - Eigen::Vector2d(p0.x() - disparity - frac, p0.y());
    EXPECT_LT(err.norm(), 0.4) << k;
    sum_sq += err.squaredNorm();
    EXPECT_GT(m.score, 0.95);
  }
  EXPECT_GE(good, 18);
  const double rms = std::sqrt(sum_sq / std::max(good, 1));
  std::printf("NCC sub-pixel error RMS %.3f px over %d matches\n", rms, good);
  EXPECT_LT(rms, 0.2);
}

TEST(NccMatcher, FlatPatchesAndOutsideClicksFailClearly) {
  const Camera cam = TestCamera();
  GrayImage flat;
  flat.width = cam.width;
  flat.height = cam.height;
  flat.pixels.assign(cam.width * cam.height, 100.f);
  const Rigid3d rel(Eigen::Quaterniond::Identity(), {-0.3, 0, 0});
  NccMatch m = MatchAlongEpipolar(flat, flat, cam, rel, {100, 100});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.message.find("flat"), std::string::npos);
  const GrayImage tex = Texture(cam.width, cam.height, 0, 2);
  m = MatchAlongEpipolar(tex, tex, cam, rel, {2, 100});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.message.find("outside"), std::string::npos);
}

TEST(NccMatcher, RepeatedPatternIsAmbiguous) {
  // Vertical stripes with a 12 px period: along a horizontal epipolar line every period matches.
  const Camera cam = TestCamera();
  GrayImage stripes;
  stripes.width = cam.width;
  stripes.height = cam.height;
  stripes.pixels.resize(cam.width * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      stripes.pixels[y * cam.width + x] =
          static_cast<float>(128 + 80 * std::sin(2 * M_PI * x / 12.0) + 10 * std::sin(y * 0.3));
  const Rigid3d rel(Eigen::Quaterniond::Identity(), {-0.3, 0, 0});
  const NccMatch m = MatchAlongEpipolar(stripes, stripes, cam, rel, {150, 120});
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.message.find("ambiguous"), std::string::npos) << m.message;
}

TEST(NccMatcher, PatchNccOfIdenticalPatchesIsOne) {
  const GrayImage tex = Texture(100, 100, 0, 3);
  EXPECT_NEAR(PatchNcc(tex, {50, 50}, tex, {50, 50}, 5), 1.0, 1e-6);
  EXPECT_LT(PatchNcc(tex, {50, 50}, tex, {20, 70}, 5), 0.9);
  EXPECT_EQ(PatchNcc(tex, {2, 50}, tex, {50, 50}, 5), -1);
}

}  // namespace
}  // namespace plumbline
