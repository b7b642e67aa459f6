// The metric options check themselves, and the algorithms refuse options that fail.
#include <gtest/gtest.h>

#include "../../src/metric/view_consistency.hpp"
#include "../common/option_check_cases.hpp"
#include "plumbline/metric/corner_snap.hpp"
#include "plumbline/metric/inspect.hpp"
#include "plumbline/metric/keyframe_place.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/metric/window_detector.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(MetricOptionsCheck, DefaultsPass) {
  EXPECT_EQ(CheckMessage(WindowDetectorOptions{}), "");
  EXPECT_EQ(CheckMessage(CornerSnapOptions{}), "");
  EXPECT_EQ(CheckMessage(MeasureOptions{}), "");
  EXPECT_EQ(CheckMessage(InspectOptions{}), "");
  EXPECT_EQ(CheckMessage(KeyframeCheckOptions{}), "");
  EXPECT_EQ(CheckMessage(RelocaliseOptions{}), "");
  EXPECT_EQ(CheckMessage(PlaceOptions{}), "");
  EXPECT_EQ(CheckMessage(RegisterProjectOptions{}), "");
  EXPECT_EQ(CheckMessage(view_consistency::Options{}), "");
}

TEST(MetricOptionsCheck, TheMessageNamesTheFieldAndTheValue) {
  WindowDetectorOptions detector;
  detector.threshold_min = 230;  // above threshold_max (220)
  EXPECT_EQ(CheckMessage(detector), "threshold_min must be <= threshold_max (got 230 > 220)");
  InspectOptions inspect;
  inspect.detector.min_levels = 0;
  EXPECT_EQ(CheckMessage(inspect), "detector.min_levels must be >= 1 (got 0)");
  inspect = {};
  inspect.tolerance_m = -0.02;
  EXPECT_EQ(CheckMessage(inspect), "tolerance_m must be >= 0 (got -0.02)");
  // Nested options are checked by the options that hold them.
  KeyframeCheckOptions check;
  check.detector.blur_sigma_px = -1;
  EXPECT_EQ(CheckMessage(check), "keyframe check: detector.blur_sigma_px must be >= 0 (got -1)");
  RegisterProjectOptions project;
  project.registration.ncc.max_peaks = 0;
  EXPECT_EQ(CheckMessage(project), "registration.ncc.max_peaks must be >= 1 (got 0)");
  project = {};
  project.check.min_windows = 0;
  EXPECT_EQ(CheckMessage(project), "keyframe check: min_windows must be at least 1");
  project.check_keyframes = false;  // the check does not run: its options do not matter
  EXPECT_EQ(CheckMessage(project), "");
  PlaceOptions place;
  place.registration.refine.click_sigma_px = 0;
  EXPECT_EQ(CheckMessage(place), "registration.refine.click_sigma_px must be > 0 (got 0)");
}

TEST(MetricOptionsCheck, EachRuleRefusesABadValue) {
  ExpectEachRefused<WindowDetectorOptions>({
      {[](auto& o) { o.min_area_fraction = -0.1; }, "min_area_fraction"},
      {[](auto& o) { o.max_area_fraction = 1.5; }, "max_area_fraction"},
      {[](auto& o) { o.min_area_fraction = 0.6; }, "min_area_fraction"},
      {[](auto& o) { o.approx_epsilon_fraction = kNan; }, "approx_epsilon_fraction"},
      {[](auto& o) { o.min_convexity = 2; }, "min_convexity"},
      {[](auto& o) { o.max_corner_angle_deviation_deg = 95; }, "max_corner_angle_deviation_deg"},
      {[](auto& o) { o.threshold_min = -1; }, "threshold_min"},
      {[](auto& o) { o.threshold_max = 256; }, "threshold_max"},
      {[](auto& o) { o.threshold_step = 0; }, "threshold_step"},
      {[](auto& o) { o.blur_sigma_px = kInf; }, "blur_sigma_px"},
      {[](auto& o) { o.min_hole_fraction = -0.35; }, "min_hole_fraction"},
      {[](auto& o) { o.max_hole_fraction = 1.1; }, "max_hole_fraction"},
      {[](auto& o) { o.min_hole_fraction = 0.98; }, "min_hole_fraction"},
      {[](auto& o) { o.max_island_fraction = -0.05; }, "max_island_fraction"},
      {[](auto& o) { o.max_aspect_ratio = 0.5; }, "max_aspect_ratio"},
      {[](auto& o) { o.border_margin_px = -1; }, "border_margin_px"},
      {[](auto& o) { o.merge_tolerance_fraction = -0.04; }, "merge_tolerance_fraction"},
      {[](auto& o) { o.min_levels = 0; }, "min_levels"},
      {[](auto& o) { o.refine_side_fraction = 1.3; }, "refine_side_fraction"},
  });
  ExpectEachRefused<CornerSnapOptions>({
      {[](auto& o) { o.half_window_px = 0; }, "half_window_px"},
      {[](auto& o) { o.max_shift_px = -4; }, "max_shift_px"},
      {[](auto& o) { o.blur_sigma_px = kNan; }, "blur_sigma_px"},
      {[](auto& o) { o.min_corner_strength = -20; }, "min_corner_strength"},
  });
  ExpectEachRefused<MeasureOptions>({
      {[](auto& o) { o.click_sigma_px = -1; }, "click_sigma_px"},
      {[](auto& o) { o.scale_sigma_rel = kInf; }, "scale_sigma_rel"},
      {[](auto& o) { o.translation_sigma_m = -0.01; }, "translation_sigma_m"},
      {[](auto& o) { o.min_cos_incidence = 1.5; }, "min_cos_incidence"},
  });
  ExpectEachRefused<InspectOptions>({
      {[](auto& o) { o.tolerance_m = kNan; }, "tolerance_m"},
      {[](auto& o) { o.views = 0; }, "views"},
      {[](auto& o) { o.views = 9; }, "max_views_tried"},
      {[](auto& o) { o.match_centre_fraction = 0; }, "match_centre_fraction"},
      {[](auto& o) { o.match_area_ratio = 0.9; }, "match_area_ratio"},
      {[](auto& o) { o.corner_sigma_px = -0.5; }, "corner_sigma_px"},
      {[](auto& o) { o.detector.threshold_step = -6; }, "detector.threshold_step"},
      {[](auto& o) { o.threads = -1; }, "threads"},
  });
  ExpectEachRefused<RelocaliseOptions>({
      {[](auto& o) { o.keyframes_per_run = 0; }, "keyframes_per_run"},
      {[](auto& o) { o.max_pose_rms_px = 0; }, "max_pose_rms_px"},
      {[](auto& o) { o.candidates = 0; }, "candidates"},
      {[](auto& o) { o.score_margin = -3; }, "score_margin"},
      {[](auto& o) { o.min_point_margin = kNan; }, "min_point_margin"},
      {[](auto& o) { o.min_confirmations = -1; }, "min_confirmations"},
      {[](auto& o) { o.min_run_keyframes = 0; }, "min_run_keyframes"},
      {[](auto& o) { o.check.detector.min_levels = 0; }, "detector.min_levels"},
  });
  ExpectEachRefused<view_consistency::Options>({
      {[](auto& o) { o.samples_per_keyframe = 0; }, "samples_per_keyframe"},
      {[](auto& o) { o.neighbours = 0; }, "neighbours"},
      {[](auto& o) { o.max_view_angle_deg = 200; }, "max_view_angle_deg"},
      {[](auto& o) { o.patch_radius = 0; }, "patch_radius"},
      {[](auto& o) { o.sample_spacing_px = 0; }, "sample_spacing_px"},
      {[](auto& o) { o.search_radius = -1; }, "search_radius"},
      {[](auto& o) { o.threads = -2; }, "threads"},
  });
}

TEST(MetricOptionsCheck, TheAlgorithmsRefuseBadOptionsWithTheMessage) {
  CornerSnapOptions snap;
  snap.half_window_px = 0;
  const CornerSnap s = SnapCorner(GrayImage{}, {10, 10}, snap);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.error, "half_window_px must be >= 1 (got 0)");

  // DetectWindows has no message channel: bad options are a precondition that throws, naming
  // the field.
  GrayImage image;
  image.width = image.height = 8;
  image.pixels.assign(64, 0.f);
  WindowDetectorOptions detector;
  detector.max_aspect_ratio = kNan;
  const std::string thrown =
      check_test::PreconditionMessage([&] { (void)DetectWindows(image, detector); });
  EXPECT_NE(thrown.find("max_aspect_ratio must be a finite number >= 1 (got nan)"),
            std::string::npos)
      << thrown;
}

}  // namespace
}  // namespace plumbline
