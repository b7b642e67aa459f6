// Options::Check() of the metric module (KeyframeCheckOptions::Check lives in keyframe_check.cpp,
// RegisterProjectOptions::Check in register_project.cpp). Each refuses only what its algorithm
// cannot use.
#include "plumbline/metric/corner_snap.hpp"
#include "plumbline/metric/inspect.hpp"
#include "plumbline/metric/keyframe_place.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/window_detector.hpp"
#include "plumbline/util/option_rules.hpp"
#include "view_consistency.hpp"

namespace plumbline {

namespace rule = option_rules;

Status WindowDetectorOptions::Check() const {
  return rule::FirstError({
      rule::Fraction("min_area_fraction", min_area_fraction),
      rule::Fraction("max_area_fraction", max_area_fraction),
      rule::NotAbove("min_area_fraction", min_area_fraction, "max_area_fraction",
                     max_area_fraction),
      rule::NotNegative("approx_epsilon_fraction", approx_epsilon_fraction),
      rule::Fraction("min_convexity", min_convexity),
      rule::InRange("max_corner_angle_deviation_deg", max_corner_angle_deviation_deg, 0, 90),
      rule::CountInRange("threshold_min", threshold_min, 0, 255),  // grey levels
      rule::CountInRange("threshold_max", threshold_max, 0, 255),
      rule::NotAbove("threshold_min", threshold_min, "threshold_max", threshold_max),
      rule::CountAtLeast("threshold_step", threshold_step, 1),
      rule::NotNegative("blur_sigma_px", blur_sigma_px),
      rule::Fraction("min_hole_fraction", min_hole_fraction),
      rule::Fraction("max_hole_fraction", max_hole_fraction),
      rule::NotAbove("min_hole_fraction", min_hole_fraction, "max_hole_fraction",
                     max_hole_fraction),
      rule::Fraction("max_island_fraction", max_island_fraction),
      rule::AtLeast("max_aspect_ratio", max_aspect_ratio, 1),  // longer side over shorter
      rule::CountAtLeast("border_margin_px", border_margin_px, 0),
      rule::NotNegative("merge_tolerance_fraction", merge_tolerance_fraction),
      rule::CountAtLeast("min_levels", min_levels, 1),
      rule::Fraction("refine_side_fraction", refine_side_fraction),
  });
}

Status CornerSnapOptions::Check() const {
  return rule::FirstError({
      rule::CountAtLeast("half_window_px", half_window_px, 1),  // cornerSubPix needs a window
      rule::NotNegative("max_shift_px", max_shift_px),
      rule::NotNegative("blur_sigma_px", blur_sigma_px),
      rule::NotNegative("min_corner_strength", min_corner_strength),
  });
}

Status MeasureOptions::Check() const {
  return rule::FirstError({
      rule::NotNegative("click_sigma_px", click_sigma_px),
      rule::NotNegative("scale_sigma_rel", scale_sigma_rel),
      rule::NotNegative("translation_sigma_m", translation_sigma_m),
      rule::Fraction("min_cos_incidence", min_cos_incidence),
  });
}

Status InspectOptions::Check() const {
  return rule::FirstError({
      rule::NotNegative("tolerance_m", tolerance_m),
      rule::CountAtLeast("views", views, 1),
      rule::NotAbove("views", views, "max_views_tried", max_views_tried),
      rule::Positive("match_centre_fraction", match_centre_fraction),
      rule::AtLeast("match_area_ratio", match_area_ratio, 1),  // areas within [1/r, r]
      rule::NotNegative("corner_sigma_px", corner_sigma_px),
      rule::Within("detector", detector.Check()),
      rule::CountAtLeast("threads", threads, 0),
  });
}

Status RelocaliseOptions::Check() const {
  return rule::FirstError({
      rule::CountAtLeast("keyframes_per_run", keyframes_per_run, 1),
      rule::Positive("max_pose_rms_px", max_pose_rms_px),
      rule::CountAtLeast("candidates", candidates, 1),
      rule::NotNegative("score_margin", score_margin),
      rule::NotNegative("min_point_margin", min_point_margin),
      rule::CountAtLeast("min_confirmations", min_confirmations, 0),
      rule::CountAtLeast("min_run_keyframes", min_run_keyframes, 1),
      check.Check(),  // its messages name it already ("keyframe check: ...")
  });
}

Status PlaceOptions::Check() const {
  return rule::FirstError({rule::Within("registration", registration.Check()), check.Check()});
}

namespace view_consistency {

Status Options::Check() const {
  return rule::FirstError({
      rule::CountAtLeast("samples_per_keyframe", samples_per_keyframe, 1),
      rule::CountAtLeast("neighbours", neighbours, 1),
      rule::InRange("max_view_angle_deg", max_view_angle_deg, 0, 180),
      rule::CountAtLeast("patch_radius", patch_radius, 1),  // NCC needs more than one sample
      rule::Positive("sample_spacing_px", sample_spacing_px),
      rule::CountAtLeast("search_radius", search_radius, 0),
      rule::CountAtLeast("threads", threads, 0),
  });
}

}  // namespace view_consistency

}  // namespace plumbline
