// Options::Check() of the evaluation module (TextureMethodsOptions::Check lives in
// texture_methods.cpp).
#include "plumbline/eval/edge_locator.hpp"
#include "plumbline/eval/paper_experiment.hpp"
#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status ExperimentOptions::Check() const {
  return rule::FirstError({rule::NotNegative("click_noise_px", click_noise_px),
                           rule::CountAtLeast("max_windows", max_windows, 1)});
}

Status EdgeLocatorOptions::Check() const {
  return rule::FirstError({
      rule::Positive("search_px", search_px),
      rule::InRange("end_margin", end_margin, 0, 0.5),  // of the segment, at each end
      rule::NotNegative("min_end_margin_px", min_end_margin_px),
      rule::CountAtLeast("scan_step_px", scan_step_px, 1), rule::NotNegative("min_step", min_step),
      // A fraction of the peak's difference; a huge one (edge_straightness's 1e9) takes any.
      rule::NotNegativeOrInfinite("max_rival", max_rival),
      rule::NotNegativeOrInfinite("max_extra_spread_px", max_extra_spread_px),  // infinity: off
      rule::Fraction("min_relative_step", min_relative_step),
      rule::CountAtLeast("smooth_lines", smooth_lines, 1),
      rule::CountAtLeast("min_samples", min_samples, 2),  // a line through two crossings at least
  });
}

Status TextureEvalOptions::Check() const {
  // The renders are written as <views_prefix>_<i>.png.
  if (!views_dir.empty() && views_prefix.empty())
    return Error{"views_prefix must not be empty when views_dir is set"};
  return rule::FirstError({
      rule::CountAtLeast("views", views, 1),
      rule::CountAtLeast("threads", threads, 0),
      rule::CountAtLeast("supersample", supersample, 0),  // 0: the site's own
      rule::CountAtLeast("min_edge_length_px", min_edge_length_px, 0),
      rule::InRange("max_edge_view_angle_deg", max_edge_view_angle_deg, 0, 90),
      rule::Within("edge_locator", edge_locator.Check()),
  });
}

}  // namespace plumbline
