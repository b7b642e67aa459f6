// Window detection (paper section 5.5) against the synthetic sites' ground truth: every keyframe's
// detections vs the as-built windows fully in view (all four outer frame corners project inside the
// image with the true pose and nothing in the as-built model hides them).
#include "plumbline/metric/window_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/image/gray_image.hpp"
#include "plumbline/inputs/site.hpp"

namespace plumbline {
namespace {

struct Evaluation {
  int detections = 0, true_positives = 0,
      ignored = 0;  // ignored: matches a window not fully in view
  int windows_in_view = 0, windows_found = 0;
  double corner_sq_sum = 0;
  int corner_count = 0;
  double max_corner_error = 0;

  double precision() const {
    const int counted = detections - ignored;
    return counted > 0 ? static_cast<double>(true_positives) / counted : 1.0;
  }
  double recall() const {
    return windows_in_view > 0 ? static_cast<double>(windows_found) / windows_in_view : 1.0;
  }
  double corner_rms() const {
    return corner_count > 0 ? std::sqrt(corner_sq_sum / corner_count) : 0;
  }
};

// A window's corners in the image with the true pose, and whether it is fully in view.
struct ProjectedWindow {
  std::array<Eigen::Vector2d, 4> corners;
  bool projects = false;  // all corners in front of the camera (maybe outside the image)
  bool fully_in_view = false;
};

ProjectedWindow ProjectWindow(const Site& site, const SiteKeyframeTruth& kf,
                              const SiteWindowTruth& window, const RayCaster& caster) {
  ProjectedWindow out;
  const Eigen::Vector3d centre_in_cad = kf.cam_from_cad.inverse().translation;
  out.projects = true;
  out.fully_in_view = true;
  for (int k = 0; k < 4; ++k) {
    const auto px = site.camera.Project(kf.cam_from_cad * window.asbuilt_corners[k]);
    if (!px) {
      out.projects = out.fully_in_view = false;
      return out;
    }
    out.corners[k] = *px;
    if (!site.camera.IsInside(*px)) out.fully_in_view = false;
    const Eigen::Vector3d to_corner = window.asbuilt_corners[k] - centre_in_cad;
    const double dist = to_corner.norm();
    // Stop short of the corner: the frame is flush with the wall around it.
    if (caster.Occluded(centre_in_cad, to_corner / dist, 1e-3, dist - 0.05)) {
      out.fully_in_view = false;
    }
  }
  return out;
}

// Matching tolerance: all four corners within max(3 px, 5% of the window's size in the image).
double Tolerance(const std::array<Eigen::Vector2d, 4>& c) {
  const double size =
      ((c[1] - c[0]).norm() + (c[2] - c[3]).norm() + (c[3] - c[0]).norm() + (c[2] - c[1]).norm()) /
      4;
  return std::max(3.0, 0.05 * size);
}

std::optional<double> MaxCornerError(const DetectedWindow& d, const ProjectedWindow& w) {
  double worst = 0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, (d.corners[k] - w.corners[k]).norm());
  if (worst > Tolerance(w.corners)) return std::nullopt;
  return worst;
}

// gain and noise_sigma change the keyframes photometrically (exposure, sensor noise; fixed seed).
Evaluation EvaluateSite(const std::filesystem::path& dir, float gain = 1.0f,
                        float noise_sigma = 0.0f) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  Evaluation ev;
  auto site = LoadSite(dir);
  EXPECT_TRUE(site.ok()) << (site.ok() ? "" : site.error().message);
  if (!site.ok()) return ev;
  auto asbuilt = LoadCadModel(site->asbuilt_model);
  EXPECT_TRUE(asbuilt.ok()) << (asbuilt.ok() ? "" : asbuilt.error().message);
  if (!asbuilt.ok()) return ev;
  const RayCaster caster(*asbuilt);
  for (const auto& kf : site->keyframes) {
    auto image = LoadGrayImage(site->dir / kf.image);
    EXPECT_TRUE(image.ok()) << (image.ok() ? "" : image.error().message);
    if (!image.ok()) continue;
    if (gain != 1.0f || noise_sigma > 0) {
      for (float& v : image->pixels)
        v = std::clamp(v * gain + noise_sigma * noise(rng), 0.0f, 255.0f);
    }
    const auto detections = DetectWindows(*image);
    std::vector<ProjectedWindow> windows;
    for (const auto& w : site->windows) windows.push_back(ProjectWindow(*site, kf, w, caster));
    std::vector<bool> found(windows.size(), false);
    int tp_here = 0, fp_here = 0;
    for (const auto& d : detections) {
      ++ev.detections;
      bool matched = false, ignored = false;
      for (size_t i = 0; i < windows.size(); ++i) {
        if (!windows[i].projects) continue;
        const auto err = MaxCornerError(d, windows[i]);
        if (!err) continue;
        if (!windows[i].fully_in_view) {
          ignored = true;
          continue;
        }
        matched = true;
        if (!found[i]) {
          found[i] = true;
          for (int k = 0; k < 4; ++k) {
            const double e = (d.corners[k] - windows[i].corners[k]).norm();
            ev.corner_sq_sum += e * e;
            ++ev.corner_count;
            ev.max_corner_error = std::max(ev.max_corner_error, e);
          }
        }
        break;
      }
      if (matched) {
        ++ev.true_positives, ++tp_here;
      } else if (ignored) {
        ++ev.ignored;
      } else {
        ++fp_here;
      }
    }
    int in_view_here = 0, found_here = 0;
    for (size_t i = 0; i < windows.size(); ++i) {
      if (!windows[i].fully_in_view) continue;
      ++in_view_here;
      if (found[i]) {
        ++found_here;
      } else if (std::getenv("PLUMBLINE_DETECTOR_VERBOSE")) {
        std::printf("  %s: missed window %s at (%.1f %.1f) (%.1f %.1f) (%.1f %.1f) (%.1f %.1f)\n",
                    kf.image.c_str(), site->windows[i].element.c_str(), windows[i].corners[0].x(),
                    windows[i].corners[0].y(), windows[i].corners[1].x(), windows[i].corners[1].y(),
                    windows[i].corners[2].x(), windows[i].corners[2].y(), windows[i].corners[3].x(),
                    windows[i].corners[3].y());
      }
    }
    ev.windows_in_view += in_view_here;
    ev.windows_found += found_here;
    if (std::getenv("PLUMBLINE_DETECTOR_VERBOSE") && (fp_here > 0 || found_here < in_view_here)) {
      std::printf("  %s: %d detections, %d false, %d/%d windows found\n", kf.image.c_str(),
                  static_cast<int>(detections.size()), fp_here, found_here, in_view_here);
    }
  }
  return ev;
}

void Print(const char* name, const Evaluation& ev) {
  std::printf(
      "%s: precision %.3f (%d/%d, %d ignored), recall %.3f (%d/%d), corner RMS %.2f px, max %.2f "
      "px\n",
      name, ev.precision(), ev.true_positives, ev.detections - ev.ignored, ev.ignored, ev.recall(),
      ev.windows_found, ev.windows_in_view, ev.corner_rms(), ev.max_corner_error);
}

TEST(WindowDetector, TinySiteMatchesGroundTruth) {
  const auto ev = EvaluateSite(TINY_SITE);
  Print("tiny", ev);
  ASSERT_GT(ev.windows_in_view, 0);
  EXPECT_GE(ev.precision(), 0.95);
  EXPECT_GE(ev.recall(), 0.95);
  EXPECT_LT(ev.corner_rms(), 1.0);
}

// Exposure and sensor noise: darker and brighter keyframes with noise keep the detections, since
// the threshold ladder does not depend on one grey level.
TEST(WindowDetector, TinySiteUnderExposureAndNoise) {
  for (const float gain : {0.7f, 1.2f}) {
    const auto ev = EvaluateSite(TINY_SITE, gain, 4.0f);
    Print(gain < 1 ? "tiny, gain 0.7, noise 4" : "tiny, gain 1.2, noise 4", ev);
    EXPECT_GE(ev.precision(), 0.95);
    EXPECT_GE(ev.recall(), 0.95);
    EXPECT_LT(ev.corner_rms(), 1.5);
  }
}

TEST(WindowDetector, PaperSite) {
  const char* dir = PAPER_SITE;  // generated by the ctest fixture paper_site (tests/synth)
  const auto ev = EvaluateSite(dir);
  Print("paper", ev);
  ASSERT_GT(ev.windows_in_view, 0);
  EXPECT_GE(ev.precision(), 0.95);
  EXPECT_GE(ev.recall(), 0.95);
  EXPECT_LT(ev.corner_rms(), 1.0);
}

TEST(WindowDetector, FlatImageHasNoWindows) {
  GrayImage flat;
  flat.width = 640;
  flat.height = 480;
  flat.pixels.assign(static_cast<size_t>(flat.width) * flat.height, 128.0f);
  EXPECT_TRUE(DetectWindows(flat).empty());
}

TEST(WindowDetector, SkyGradientHasNoWindows) {
  GrayImage sky;
  sky.width = 640;
  sky.height = 480;
  sky.pixels.resize(static_cast<size_t>(sky.width) * sky.height);
  for (int y = 0; y < sky.height; ++y) {
    for (int x = 0; x < sky.width; ++x)
      sky.pixels[y * sky.width + x] = 140.0f + 40.0f * y / sky.height;
  }
  EXPECT_TRUE(DetectWindows(sky).empty());
}

// A drawn frame: bright ring on a darker wall around dark glass. The outer corners come back
// in order TL, TR, BR, BL within a pixel.
TEST(WindowDetector, DrawnFrameGivesOuterCorners) {
  GrayImage img;
  img.width = 400;
  img.height = 300;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height, 70.0f);
  auto fill = [&](int x0, int y0, int x1, int y1, float v) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) img.pixels[y * img.width + x] = v;
  };
  fill(100, 60, 260, 200, 180.0f);  // frame outline: pixels [100, 260) x [60, 200)
  fill(110, 70, 250, 190, 60.0f);   // glass
  const auto found = DetectWindows(img);
  ASSERT_EQ(found.size(), 1u);
  // The outer edge lies between pixel centres 99 and 100 (and 259 and 260).
  const std::array<Eigen::Vector2d, 4> expect = {
      Eigen::Vector2d(99.5, 59.5), Eigen::Vector2d(259.5, 59.5), Eigen::Vector2d(259.5, 199.5),
      Eigen::Vector2d(99.5, 199.5)};
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((found[0].corners[k] - expect[k]).norm(), 1.0)
        << "corner " << k << ": " << found[0].corners[k].transpose();
  }
  EXPECT_NEAR(found[0].width_px, 160, 1.5);
  EXPECT_NEAR(found[0].height_px, 140, 1.5);
}

TEST(WindowDetector, EmptyImageThrows) { EXPECT_THROW(DetectWindows(GrayImage{}), std::exception); }

}  // namespace
}  // namespace plumbline
