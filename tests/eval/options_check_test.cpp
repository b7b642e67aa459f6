// The evaluation options check themselves, and the evaluations refuse options that fail.
#include <gtest/gtest.h>

#include <vector>

#include "../common/option_check_cases.hpp"
#include "plumbline/eval/edge_locator.hpp"
#include "plumbline/eval/paper_experiment.hpp"
#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/eval/texture_methods.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(EvalOptionsCheck, DefaultsPass) {
  EXPECT_EQ(CheckMessage(ExperimentOptions{}), "");
  EXPECT_EQ(CheckMessage(EdgeLocatorOptions{}), "");
  EXPECT_EQ(CheckMessage(TextureEvalOptions{}), "");
  EXPECT_EQ(CheckMessage(TextureMethodsOptions{}), "");
}

TEST(EvalOptionsCheck, DocumentedSpecialValuesPass) {
  EdgeLocatorOptions blurred;  // as the model's edges are measured (edge_straightness.cpp)
  blurred.max_rival = 1e9;
  blurred.max_extra_spread_px = kInf;  // "infinity turns it off"
  blurred.min_samples = 2;
  EXPECT_EQ(CheckMessage(blurred), "");
  TextureEvalOptions own_supersampling;
  own_supersampling.supersample = 0;
  EXPECT_EQ(CheckMessage(own_supersampling), "");
}

TEST(EvalOptionsCheck, EachRuleRefusesABadValue) {
  ExpectEachRefused<ExperimentOptions>({
      {[](auto& o) { o.click_noise_px = -1; }, "click_noise_px"},
      {[](auto& o) { o.click_noise_px = kInf; }, "click_noise_px"},
      {[](auto& o) { o.max_windows = 0; }, "max_windows"},
  });
  ExpectEachRefused<EdgeLocatorOptions>({
      {[](auto& o) { o.search_px = 0; }, "search_px"},
      {[](auto& o) { o.end_margin = 0.6; }, "end_margin"},
      {[](auto& o) { o.min_end_margin_px = -6; }, "min_end_margin_px"},
      {[](auto& o) { o.scan_step_px = 0; }, "scan_step_px"},
      {[](auto& o) { o.min_step = kNan; }, "min_step"},
      {[](auto& o) { o.max_rival = -0.35; }, "max_rival"},
      {[](auto& o) { o.max_extra_spread_px = kNan; }, "max_extra_spread_px"},
      {[](auto& o) { o.min_relative_step = 1.5; }, "min_relative_step"},
      {[](auto& o) { o.smooth_lines = 0; }, "smooth_lines"},
      {[](auto& o) { o.min_samples = 1; }, "min_samples"},
  });
  ExpectEachRefused<TextureEvalOptions>({
      {[](auto& o) { o.views = 0; }, "views"},
      {[](auto& o) { o.threads = -1; }, "threads"},
      {[](auto& o) { o.supersample = -2; }, "supersample"},
      {[](auto& o) { o.min_edge_length_px = -40; }, "min_edge_length_px"},
      {[](auto& o) { o.max_edge_view_angle_deg = 120; }, "max_edge_view_angle_deg"},
      {[](auto& o) { o.edge_locator.scan_step_px = -1; }, "edge_locator.scan_step_px"},
  });
  TextureEvalOptions unnamed;
  unnamed.views_dir = "renders";
  unnamed.views_prefix.clear();
  EXPECT_EQ(CheckMessage(unnamed), "views_prefix must not be empty when views_dir is set");
  // The nested options, by their member's name.
  TextureMethodsOptions methods;
  methods.texture.texel_size_m = -0.01;
  EXPECT_EQ(CheckMessage(methods), "texture.texel_size_m must be > 0 (got -0.01)");
  methods = {};
  methods.eval.views = 0;
  EXPECT_EQ(CheckMessage(methods), "eval.views must be >= 1 (got 0)");
}

TEST(EvalOptionsCheck, TheEvaluationsRefuseBadOptionsWithTheMessage) {
  // Checked before the site is read: the paths need not exist.
  TextureMethodsOptions methods;
  methods.texture.texel_samples = 0;
  const auto evaluated = EvaluateTextureMethods("no-such-site", "no-such.plumbline", methods);
  ASSERT_FALSE(evaluated.ok());
  EXPECT_EQ(evaluated.error().message, "texture.texel_samples must be >= 1 (got 0)");

  // The edge locator has no message channel: bad options are a precondition that throws.
  const std::vector<float> grey(64 * 64, 100.f);
  EdgeLocatorOptions edge;
  edge.smooth_lines = 0;
  const GreyImageView image{grey.data(), 64, 64, nullptr};
  const std::string thrown = check_test::PreconditionMessage([&] {
    (void)LocateStepEdge(image, {10, 10}, {10, 50}, /*bright_left=*/true, edge);
  });
  EXPECT_NE(thrown.find("smooth_lines must be >= 1 (got 0)"), std::string::npos) << thrown;
}

}  // namespace
}  // namespace plumbline
