// Options::Check() of the registration module (SecondViewOptions::Check lives in second_view.cpp).
// Each refuses only what its algorithm cannot use; the special values the headers document
// (0 = automatic depth range, 0 = no scale search) stay valid.
#include "plumbline/registration/ncc_matcher.hpp"
#include "plumbline/registration/pose_from_four.hpp"
#include "plumbline/registration/refine.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/registration/triangulation.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status PoseFromFourOptions::Check() const {
  return rule::FirstError({rule::Positive("max_fourth_point_error_px", max_fourth_point_error_px),
                           rule::CountAtLeast("refine_iterations", refine_iterations, 0)});
}

Status NccOptions::Check() const {
  return rule::FirstError({
      rule::CountAtLeast("patch_radius", patch_radius, 1),
      rule::NotNegative("band_px", band_px),
      rule::NotNegative("min_depth", min_depth),
      rule::NotNegative("max_depth", max_depth),
      rule::InRange("min_score", min_score, -1, 1),  // an NCC
      rule::Fraction("max_second_ratio", max_second_ratio),
      rule::NotNegative("min_peak_separation_px", min_peak_separation_px),
      rule::CountAtLeast("max_peaks", max_peaks, 1),
  });
}

Status TriangulationOptions::Check() const {
  // Two rays meet at less than 180 degrees; a bound at 180 would refuse every point.
  if (!(min_parallax_deg >= 0 && min_parallax_deg < 180))
    return rule::Bad("min_parallax_deg", "in [0, 180)", rule::Shown(min_parallax_deg));
  return Ok{};
}

Status RefineOptions::Check() const {
  // The starts at scale factors 1 - k * scale_search_step must keep a positive scale.
  if (!(scale_search_range < 1))
    return rule::Bad("scale_search_range", "< 1", rule::Shown(scale_search_range));
  return rule::FirstError({
      rule::CountAtLeast("outer_iterations", outer_iterations, 1),
      rule::CountAtLeast("max_points", max_points, 1),
      rule::Positive("initial_gate_m", initial_gate_m),
      rule::Positive("final_gate_m", final_gate_m),
      // The gate shrinks from the initial to the final one.
      rule::NotAbove("final_gate_m", final_gate_m, "initial_gate_m", initial_gate_m),
      rule::Positive("surface_sigma_m", surface_sigma_m),
      rule::Positive("click_sigma_px", click_sigma_px),
      rule::CountAtLeast("solver_iterations", solver_iterations, 1),
      rule::CountAtLeast("tukey_iterations", tukey_iterations, 0),
      rule::Positive("tukey_sigmas", tukey_sigmas),
      rule::NotNegative("scale_search_range", scale_search_range),  // 0: no scale search
      rule::NotNegative("scale_search_step", scale_search_step),
      rule::CountAtLeast("search_points", search_points, 1),
      rule::CountAtLeast("search_iterations", search_iterations, 1),
      rule::CountAtLeast("threads", threads, 1),
  });
}

Status RegistrationOptions::Check() const {
  if (method != "paper" && method != "refined")
    return rule::Bad("method", "paper or refined", "'" + method + "'");
  if (!(max_corner_offset_rel > 0))  // +infinity turns the check off
    return rule::Bad("max_corner_offset_rel", "> 0", rule::Shown(max_corner_offset_rel));
  return rule::FirstError({
      rule::Within("pose", pose.Check()),
      rule::Within("ncc", ncc.Check()),
      rule::Within("triangulation", triangulation.Check()),
      rule::Within("refine", refine.Check()),
      second_view.Check(),  // its messages name it already ("second view: ...")
      rule::NotNegative("depth_prior_radius_px", depth_prior_radius_px),
      rule::NotNegative("depth_prior_near_factor", depth_prior_near_factor),
      rule::Positive("depth_prior_far_factor", depth_prior_far_factor),
      rule::NotAbove("depth_prior_near_factor", depth_prior_near_factor, "depth_prior_far_factor",
                     depth_prior_far_factor),
      rule::InRange("min_click_spread", min_click_spread, 0, 0.5),  // a square's is 0.5
      rule::Fraction("min_map_on_model_fraction", min_map_on_model_fraction),
      rule::Positive("map_on_model_distance_m", map_on_model_distance_m),
      rule::CountAtLeast("map_on_model_points", map_on_model_points, 1),
      rule::CountInRange("max_hidden_corners", max_hidden_corners, 0, 4),
      rule::NotNegative("corner_occlusion_margin_m", corner_occlusion_margin_m),
      rule::InRange("max_image_up_angle_deg", max_image_up_angle_deg, 0, 180),
  });
}

}  // namespace plumbline
