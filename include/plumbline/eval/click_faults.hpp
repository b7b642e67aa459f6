// Degenerate and faulty registration clicks on a synthetic site (issue 15, item 6): from the true
// clicks of a few keyframes it makes the mistakes an engineer makes — two pixels swapped, the CAD
// corners in another order, one click on the neighbouring window, the four pixels collinear, the
// clicks given to a keyframe that does not see the window — runs RegisterMap on each and says
// whether it was refused, accepted and right, or accepted and wrong. Evaluation only (ground
// truth).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plumbline/eval/registration_truth.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct ClickFaultOptions {
  // Keyframes whose clicks are faulted: the site's clicked keyframe first, then others spread
  // over the site's keyframes, each clicked on the window its true pose shows nearest its centre.
  int keyframes = 1;
  // Noise draws of the true clicks per keyframe (the distribution a check's threshold is chosen
  // from); draw 0 of the site's keyframe is the site's own clicks.
  int true_draws = 1;
  std::uint64_t seed = 1;
  // An accepted registration is right within these of the truth (refined results are < 0.05 deg
  // and < 2 cm on every site of docs/registration.md; the paper's Horn-only result is not).
  double max_rotation_error_deg = 0.1;
  double max_center_error_m = 0.03;
  RegistrationOptions registration;
  // Measure without the checks of click_checks.hpp (the behaviour before issue 15 item 6).
  bool without_click_checks = false;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

enum class ClickFaultOutcome { kRefused, kRight, kWrong };

struct ClickFaultCase {
  std::string kind;  // "true", "swap", "cad order", "neighbour", "collinear", "unseen keyframe"
  std::string name;  // e.g. "swap 1-3", "click 2 on IfcWindow_S1-02_..."
  std::int64_t keyframe = 0;  // the keyframe the clicks name
  ClickFaultOutcome outcome = ClickFaultOutcome::kRefused;
  std::string message;        // RegisterMap's, when refused
  RegistrationErrors errors;  // against the truth, when accepted
  // What the checks look at, for choosing their thresholds (0 where the step was not reached).
  double p3p_max_residual_px = 0, horn_rms_rel = 0, refine_inlier_fraction = 0;
  double refine_click_max_px = 0;
  double click_spread = 0;           // QuadSpread of the pixels
  double corner_offset_rel = 0;      // the worst triangulated corner after the alignment / CAD size
  double map_on_model_fraction = 0;  // map points near the model after the alignment
  int hidden_corners = 0;            // clicked CAD corners hidden from the aligned keyframe 0
  double image_up_angle_deg = 0;     // the aligned keyframe 0's image up from the model's up
};

struct ClickFaultReport {
  std::vector<ClickFaultCase> cases;
  int keyframes_used = 0;
  int skipped = 0;  // faults that could not be made (a neighbour's corner outside the image)
};

// The counts of one kind (or of every faulty kind when kind is "faulty").
struct ClickFaultCounts {
  int cases = 0, refused = 0, right = 0, wrong = 0;
};
ClickFaultCounts CountClickFaults(const ClickFaultReport& report, const std::string& kind);

// Runs every fault on the site (which must have ground truth). Errors: unreadable site parts, a
// site without truth, options out of range.
Result<ClickFaultReport> EvaluateClickFaults(const Site& site, const ClickFaultOptions& options);

const char* ClickFaultOutcomeName(ClickFaultOutcome outcome);  // "refused", "right", "WRONG"

}  // namespace plumbline
