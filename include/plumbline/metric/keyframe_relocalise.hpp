// Re-localising keyframes the check excluded (keyframe_check.hpp) against the model (issue 12
// item 6). An excluded run of the flight is one SfM component placed wrong as a whole (COLMAP glued
// the sample preset's east facade onto the south one): its keyframes are right relative to each
// other, so one rigid correction of the run puts them right. Hypotheses come from its detected
// windows: each detection paired with each CAD window gives a pose (P3P + fourth point,
// pose_from_four.hpp) of that keyframe and so a correction of the run. Repeated windows make most
// of them plausible for one keyframe; across the run's keyframes the right one explains every
// detection with a CAD window and predicts no window where the images show none (the building's
// corners bound a facade). The best few are then checked like any registration: the run's
// keyframes, moved, must pass the keyframe check, and their views must agree with keyframes that
// were trusted before (min_confirmations pairs); else the run stays excluded. On a building whose
// facades repeat each other and that no trusted keyframe sees, no placement is confirmed: the run
// is left excluded rather than put on a wall it may not show.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct RelocaliseOptions {
  int keyframes_per_run =
      3;  // keyframes of a run whose detections seed hypotheses (most detections first)
  double max_pose_rms_px =
      10;  // a detection-to-CAD-window pose must reproject its corners this well
  // Placements verified by the full check: the best distinct ones within score_margin of the best.
  int candidates = 6;
  double score_margin = 3;
  // Of those that pass the check, the one with the most of the run's own points on the model wins
  // when it leads the next by this fraction; else the run stays excluded as ambiguous.
  double min_point_margin = 0.03;
  // Agreeing view pairs between the moved run and keyframes that were trusted before it moved;
  // fewer: the placement is unconfirmed and the run stays excluded.
  int min_confirmations = 3;
  int min_run_keyframes = 2;   // shorter runs are left excluded (one image proves little)
  KeyframeCheckOptions check;  // for detection, matching and the final check

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct RunRelocalisation {
  std::vector<std::int64_t> keyframes;  // the run
  bool relocalised = false;
  int hypotheses = 0;
  double score = 0, runner_up = 0;  // windows explained minus unexplained, over the run
  std::string reason;
};

struct RelocaliseReport {
  std::vector<RunRelocalisation> runs;  // one per excluded run
  int keyframes_relocalised = 0;
  std::string error;
};

// Tries every excluded run of `checked` (CheckKeyframes of `project`); a run that is relocalised
// gets its keyframes' cam_from_cad and its own points' CAD positions moved in `project`, and its
// checks replaced (state "relocalised"). `db` is the project as checked.
RelocaliseReport RelocaliseExcludedRuns(const SpatialDatabase& db,
                                        const KeyframeCheckReport& checked, ProjectData& project,
                                        const RelocaliseOptions& options = {});

// What follows every registration (the CLI's register, the window's wizard): `project` (registered,
// images_dir usable as it is) checked with `check` (trusted: the clicked keyframe and its
// partner), excluded runs re-localised; the verdicts and any corrected poses and points go into
// `project`. Counts by state in `counts`.
//
// With `registration` (the input and options the project was registered with): when the check
// excludes keyframes, their points pulled the refinement too (a glued facade's points lie on the
// model, a little off: on COLMAP's map of the sample preset the kept keyframes came out 8.5 cm
// from the truth, where their part of the map fits the truth to 1.1 cm). The map is then
// registered again without them (the same clicks, on SubMap of the kept keyframes), and checked
// again; project.registration becomes the new one (report_json: RegistrationReportJson).
struct RegistrationAgain {
  const RegistrationInput* input = nullptr;  // its map is the project's map
  RegistrationOptions options;
};
struct ModelCheckReport {
  KeyframeCheckReport check;
  RelocaliseReport relocalise;
  std::map<std::string, int> counts;  // agrees, undecided, excluded, relocalised
  // Registered again without the excluded keyframes (then `registration` is the new report).
  bool registered_again = false;
  int registered_again_without = 0;  // keyframes left out of it
  RegistrationReport registration;
  std::string error;
};
ModelCheckReport CheckAgainstModel(ProjectData& project, const CadModel& cad,
                                   const KeyframeCheckOptions& check,
                                   const RegistrationAgain& again = {});

}  // namespace plumbline
