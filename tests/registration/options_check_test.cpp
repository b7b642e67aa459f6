// The registration options check themselves, and the algorithms refuse options that fail.
#include <gtest/gtest.h>

#include <array>

#include "../common/option_check_cases.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(RegistrationOptionsCheck, DefaultsPass) {
  EXPECT_EQ(CheckMessage(PoseFromFourOptions{}), "");
  EXPECT_EQ(CheckMessage(NccOptions{}), "");
  EXPECT_EQ(CheckMessage(TriangulationOptions{}), "");
  EXPECT_EQ(CheckMessage(RefineOptions{}), "");
  EXPECT_EQ(CheckMessage(SecondViewOptions{}), "");
  EXPECT_EQ(CheckMessage(RegistrationOptions{}), "");
  RegistrationOptions paper;
  paper.method = "paper";
  EXPECT_EQ(CheckMessage(paper), "");
}

TEST(RegistrationOptionsCheck, DocumentedSpecialValuesPass) {
  NccOptions ncc;
  ncc.min_depth = 0.5;  // a depth range, or 0 for the automatic one
  ncc.max_depth = 40;
  EXPECT_EQ(CheckMessage(ncc), "");
  RefineOptions no_search;
  no_search.scale_search_range = 0;  // no multi-start over scale
  no_search.scale_search_step = 0;
  EXPECT_EQ(CheckMessage(no_search), "");
  TriangulationOptions any_parallax;
  any_parallax.min_parallax_deg = 0;
  EXPECT_EQ(CheckMessage(any_parallax), "");
  RegistrationOptions no_click_checks;  // each of the click checks off
  no_click_checks.min_click_spread = 0;
  no_click_checks.max_corner_offset_rel = kInf;
  no_click_checks.min_map_on_model_fraction = 0;
  no_click_checks.max_hidden_corners = 4;
  no_click_checks.max_image_up_angle_deg = 180;
  EXPECT_EQ(CheckMessage(no_click_checks), "");
}

TEST(RegistrationOptionsCheck, TheMessageNamesTheFieldAndTheValue) {
  RefineOptions refine;
  refine.final_gate_m = -0.01;
  EXPECT_EQ(CheckMessage(refine), "final_gate_m must be > 0 (got -0.01)");
  RegistrationOptions o;
  o.refine.final_gate_m = 3;
  EXPECT_EQ(CheckMessage(o), "refine.final_gate_m must be <= initial_gate_m (got 3 > 2)");
  o = {};
  o.method = "fast";
  EXPECT_EQ(CheckMessage(o), "method must be paper or refined (got 'fast')");
  o = {};
  o.second_view.max_candidates = 0;  // SecondViewOptions names itself
  EXPECT_EQ(CheckMessage(o), "second view: max_candidates must be at least 1");
}

TEST(RegistrationOptionsCheck, EachRuleRefusesABadValue) {
  ExpectEachRefused<PoseFromFourOptions>({
      {[](auto& o) { o.max_fourth_point_error_px = 0; }, "max_fourth_point_error_px"},
      {[](auto& o) { o.max_fourth_point_error_px = kInf; }, "max_fourth_point_error_px"},
      {[](auto& o) { o.refine_iterations = -1; }, "refine_iterations"},
  });
  ExpectEachRefused<NccOptions>({
      {[](auto& o) { o.patch_radius = 0; }, "patch_radius"},
      {[](auto& o) { o.band_px = -1; }, "band_px"},
      {[](auto& o) { o.band_px = kNan; }, "band_px"},
      {[](auto& o) { o.min_depth = -1; }, "min_depth"},
      {[](auto& o) { o.max_depth = kInf; }, "max_depth"},
      {[](auto& o) { o.min_score = 1.5; }, "min_score"},
      {[](auto& o) { o.max_second_ratio = -0.1; }, "max_second_ratio"},
      {[](auto& o) { o.min_peak_separation_px = -3; }, "min_peak_separation_px"},
      {[](auto& o) { o.max_peaks = 0; }, "max_peaks"},
  });
  ExpectEachRefused<TriangulationOptions>({
      {[](auto& o) { o.min_parallax_deg = -1; }, "min_parallax_deg"},
      {[](auto& o) { o.min_parallax_deg = 180; }, "min_parallax_deg"},
      {[](auto& o) { o.min_parallax_deg = kNan; }, "min_parallax_deg"},
  });
  ExpectEachRefused<RefineOptions>({
      {[](auto& o) { o.outer_iterations = 0; }, "outer_iterations"},
      {[](auto& o) { o.max_points = 0; }, "max_points"},
      {[](auto& o) { o.initial_gate_m = 0; }, "initial_gate_m"},
      {[](auto& o) { o.final_gate_m = kNan; }, "final_gate_m"},
      {[](auto& o) { o.final_gate_m = 2.5; }, "final_gate_m"},
      {[](auto& o) { o.surface_sigma_m = 0; }, "surface_sigma_m"},
      {[](auto& o) { o.click_sigma_px = -2; }, "click_sigma_px"},
      {[](auto& o) { o.solver_iterations = 0; }, "solver_iterations"},
      {[](auto& o) { o.tukey_iterations = -1; }, "tukey_iterations"},
      {[](auto& o) { o.tukey_sigmas = 0; }, "tukey_sigmas"},
      {[](auto& o) { o.scale_search_range = 1; }, "scale_search_range"},
      {[](auto& o) { o.scale_search_range = -0.1; }, "scale_search_range"},
      {[](auto& o) { o.scale_search_step = -0.02; }, "scale_search_step"},
      {[](auto& o) { o.search_points = 0; }, "search_points"},
      {[](auto& o) { o.search_iterations = 0; }, "search_iterations"},
      {[](auto& o) { o.threads = 0; }, "threads"},
  });
  ExpectEachRefused<RegistrationOptions>({
      {[](auto& o) { o.method = ""; }, "method"},
      {[](auto& o) { o.pose.refine_iterations = -1; }, "pose.refine_iterations"},
      {[](auto& o) { o.ncc.patch_radius = -1; }, "ncc.patch_radius"},
      {[](auto& o) { o.triangulation.min_parallax_deg = -1; }, "triangulation.min_parallax_deg"},
      {[](auto& o) { o.refine.threads = -1; }, "refine.threads"},
      {[](auto& o) { o.depth_prior_radius_px = -60; }, "depth_prior_radius_px"},
      {[](auto& o) { o.depth_prior_near_factor = -0.5; }, "depth_prior_near_factor"},
      {[](auto& o) { o.depth_prior_far_factor = 0; }, "depth_prior_far_factor"},
      {[](auto& o) { o.depth_prior_near_factor = 3; }, "depth_prior_near_factor"},
      {[](auto& o) { o.min_click_spread = -0.01; }, "min_click_spread"},
      {[](auto& o) { o.min_click_spread = 0.6; }, "min_click_spread"},  // a square's is 0.5
      {[](auto& o) { o.min_click_spread = kNan; }, "min_click_spread"},
      {[](auto& o) { o.max_corner_offset_rel = 0; }, "max_corner_offset_rel"},
      {[](auto& o) { o.max_corner_offset_rel = kNan; }, "max_corner_offset_rel"},
      {[](auto& o) { o.min_map_on_model_fraction = 1.5; }, "min_map_on_model_fraction"},
      {[](auto& o) { o.min_map_on_model_fraction = -0.1; }, "min_map_on_model_fraction"},
      {[](auto& o) { o.map_on_model_distance_m = 0; }, "map_on_model_distance_m"},
      {[](auto& o) { o.map_on_model_points = 0; }, "map_on_model_points"},
      {[](auto& o) { o.max_hidden_corners = -1; }, "max_hidden_corners"},
      {[](auto& o) { o.max_hidden_corners = 5; }, "max_hidden_corners"},
      {[](auto& o) { o.corner_occlusion_margin_m = -0.05; }, "corner_occlusion_margin_m"},
      {[](auto& o) { o.max_image_up_angle_deg = 181; }, "max_image_up_angle_deg"},
      {[](auto& o) { o.max_image_up_angle_deg = kNan; }, "max_image_up_angle_deg"},
  });
}

TEST(RegistrationOptionsCheck, TheAlgorithmsRefuseBadOptionsWithTheMessage) {
  // The inputs are never looked at: the options are checked first.
  const Camera camera;
  const Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 4> pixels;
  pixels.fill(pixel);
  std::array<Eigen::Vector3d, 4> points;
  points.fill(Eigen::Vector3d::Zero());
  PoseFromFourOptions pose;
  pose.max_fourth_point_error_px = -1;
  const PoseFromFourReport p = EstimatePoseFromFour(camera, pixels, points, pose);
  EXPECT_FALSE(p.success);
  EXPECT_EQ(p.message, "max_fourth_point_error_px must be > 0 (got -1)");

  TriangulationOptions triangulation;
  triangulation.min_parallax_deg = -1;
  const Triangulated t = TriangulateTwoView(camera, {}, pixel, {}, pixel, triangulation);
  EXPECT_FALSE(t.ok);
  EXPECT_EQ(t.message, CheckMessage(triangulation));

  NccOptions ncc;
  ncc.max_peaks = 0;
  const NccMatch m = MatchAlongEpipolar({}, {}, camera, {}, pixel, ncc);
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.message, "max_peaks must be >= 1 (got 0)");

  RefineOptions refine;
  refine.surface_sigma_m = kNan;
  const RefineReport f = RefineCadFromMap({}, {}, refine);
  EXPECT_FALSE(f.success);
  EXPECT_EQ(f.message, "surface_sigma_m must be a finite number > 0 (got nan)");

  RegistrationOptions registration;
  registration.refine.search_points = 0;
  const RegistrationReport r = RegisterMap({}, registration);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "refine.search_points must be >= 1 (got 0)");
}

}  // namespace
}  // namespace plumbline
