// Every registered keyframe checked against the model (issue 12, "a map can be wrong; the model
// can tell"). An SfM map of a repetitive facade can glue one facade onto another: its keyframes
// register with a fine residual and then show, through their poses, walls they never saw. Two
// tests, each from what the keyframe itself holds:
//  - windows: the CAD windows its pose shows whole, projected, against the windows the detector
//    (window_detector.hpp) finds in its image — a detection matches an outline as inspect.hpp
//    matches them (centre within a fraction of the diagonal, area within a ratio);
//  - points: its map points (CAD frame) within a distance of a CAD surface;
//  - views: what it shows of a wall against what other keyframes that see the same wall show
//    (NCC of surface patches through both poses, where the model says the keyframe sees a wall;
//    sky where the model says wall is a disagreement). Repeated windows fool the first two — COLMAP
//    glued the sample preset's east facade onto its south facade, points on the wall and windows
//    where the model has windows — and identical wall textures fool the views in mid-facade, but
//    not at the building's corners, where the glued images show the wall ending. Runs of the
//    flight are judged whole: the run of the clicked keyframe is trusted, a run whose pairs with
//    trusted runs agree is trusted, a run with enough disagreeing pairs (min_disagreeing_pairs
//    and min_disagreeing_share of its pairs with trusted runs) is excluded.
// A keyframe whose pose shows enough windows and whose image agrees with too few of them, or whose
// points mostly float off the model, is excluded (SpatialDatabase::Excluded): no query, inspection
// or texture uses it. Too little to tell (few windows, no detection at all) is "undecided" and
// kept: the detector missing windows is not evidence against the pose.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "plumbline/metric/window_detector.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline {

struct KeyframeCheckOptions {
  int min_windows = 2;                  // windows shown whole for the window test to decide
  double min_window_agreement = 0.5;    // agreeing / shown below this: excluded
  double match_centre_fraction = 0.25;  // as InspectOptions
  double match_area_ratio = 1.8;
  double point_distance_m = 0.10;   // a map point this close to a CAD surface is on the model
  int min_points = 20;              // points for the point test to decide
  double min_point_fraction = 0.3;  // on the model / observed below this: excluded
  // The views test: pairs compared on at least min_pair_samples points agree when their median
  // NCC is at least agree_ncc and disagree below disagree_ncc. Trust starts at these keyframe
  // ids (the registration's clicked and second keyframes); none = no views test.
  std::vector<std::int64_t> trusted_keyframes;
  // Keyframes of a split reconstruction's other parts that were placed (re-localised, or by clicks
  // of their own): their parts are checked like the registered one. Any other part's keyframes
  // are excluded (with trusted keyframes given).
  std::vector<std::int64_t> placed_keyframes;
  int min_pair_samples = 4;
  double agree_ncc = 0.6, disagree_ncc = 0.3;
  // A run is excluded when at least this many of its pairs with trusted runs disagree, and at
  // least this share of them.
  int min_disagreeing_pairs = 3;
  double min_disagreeing_share = 0.05;
  double run_step_factor = 3;  // the views test judges runs of the flight split at such steps
  WindowDetectorOptions detector;
  int threads = 0;  // image decoding and detection; 0 = all cores
  std::function<void(int done, int total)> progress;
  Status Check() const;
};

struct KeyframeCheckReport {
  std::vector<KeyframeCheck>
      keyframes;  // one per keyframe, map order (ProjectData::keyframe_checks)
  int agrees = 0, undecided = 0, excluded = 0;
  int pairs_compared = 0, pairs_agreeing = 0, pairs_disagreeing = 0;  // the views test
  double median_step_m = 0;  // between consecutive keyframes, CAD frame
  std::vector<int> run;      // per keyframe, its run of the flight (views test)
  std::vector<int>
      trusted_agreements;  // per keyframe, agreeing pairs with trusted runs but its own
  // Keyframes whose image could not be read: each is judged by its map points alone (the window
  // and views tests need the image), its reason naming the file; the others are checked as usual.
  int unreadable_images = 0;
  // Options out of range, or no image could be read at all; keyframes is then empty.
  std::string error;
};

// Checks every keyframe of `db` (registered); reads every keyframe's image.
KeyframeCheckReport CheckKeyframes(const SpatialDatabase& db,
                                   const KeyframeCheckOptions& options = {});

}  // namespace plumbline
