// Every window of the model inspected (issue 5 item 6): for each window element, its ranked views
// (spatial/query.hpp) are searched best first for one that shows it whole and in which the window
// detector finds a quadrilateral matching the element's reprojected outline; the detected corners
// are measured on the plane (metric/measure.hpp) — top and bottom widths, left and right heights —
// and compared with the design. A window no view shows whole, or in which nothing matching is
// detected, is listed as not measured with the reason; nothing is guessed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/window_detector.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct InspectOptions {
  double tolerance_m = 0.02;  // |as-built - design| beyond this in width or height is flagged
  // Views measured per window, best ranked first; the measurement is their mean (1 = the best
  // view only). Views that do not show the window whole or have no matching detection are skipped.
  int views = 3;
  int max_views_tried = 8;
  // A detection matches the element when its centre is within this fraction of the reprojected
  // outline's diagonal from the outline's centre and its area is within [1/r, r] of the outline's.
  double match_centre_fraction = 0.25;
  double match_area_ratio = 1.8;
  double corner_sigma_px = 0.5;  // one-sigma of a detected corner, for the propagated sigma
  WindowDetectorOptions detector;
  // Windows measured at once, each keyframe decoded once for all of them; 0 = every hardware
  // thread (at most 8).
  int threads = 0;
  // Called after each window: windows done, windows in all.
  std::function<void(int done, int total)> progress;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct WindowInspection {
  std::string element, guid;
  bool measured = false;
  std::string reason;          // why not measured ("failed: ..." when its inspection failed)
  int views_whole = 0;         // views tried that show it whole (0: no keyframe sees it whole)
  std::int64_t keyframe = -1;  // the best view measured
  std::string image;
  std::vector<std::int64_t> keyframes;  // every view measured
  double design_width_m = 0, design_height_m = 0;
  double measured_width_m = 0, measured_height_m = 0;
  double sigma_width_m = 0, sigma_height_m = 0;          // one sigma of the mean
  double deviation_width_m = 0, deviation_height_m = 0;  // measured - design
  bool flagged = false;
  std::array<Eigen::Vector2d, 4> corners_px{};  // detected in the best view, TL TR BR BL
};

struct InspectionReport {
  bool ok = false;
  std::string error;
  double tolerance_m = 0;
  std::vector<WindowInspection> windows;  // every window element, in model order
  int measured = 0, flagged = 0;
  double mean_deviation_width_m = 0, mean_deviation_height_m = 0;  // over the measured windows
};

// One window failing does not fail the inspection: a window whose image cannot be read (or whose
// measurement throws) is listed as not measured, its reason "failed: " and the error naming the
// file, and the other windows are measured. Fails (ok false, error) only on invalid options, a
// model without window elements, or windows failing and none measured (nothing at all inspected:
// the images folder is wrong, say).
InspectionReport InspectWindows(const SpatialDatabase& db, const InspectOptions& options = {});

// Against ground truth (a synthetic site): which windows the true poses show whole, their
// as-built sizes, and how the inspection did on them.
struct InspectionTruth {
  std::string element;
  double asbuilt_width_m = 0, asbuilt_height_m = 0;
  bool seen_whole = false;  // some keyframe's true pose shows all of it, unoccluded
};
struct InspectionCheck {
  int seen_whole = 0;           // windows the truth says some keyframe shows whole
  int seen_whole_measured = 0;  // of those, measured
  int measured = 0;             // all measured windows
  int truly_deviating =
      0;  // measured windows whose as-built differs from design beyond the tolerance
  int correct_flags = 0;  // measured windows whose flag agrees with the truth
  int false_flags = 0, missed_flags = 0;
  double max_abs_width_error_m = 0, max_abs_height_error_m = 0;  // measured - as-built
  double rms_width_error_m = 0, rms_height_error_m = 0;
  std::vector<std::string> missed;  // seen whole in truth but not measured
};
InspectionCheck CheckInspection(const InspectionReport& report,
                                const std::vector<InspectionTruth>& truth);

// inspection.json ({"windows": [...]} with the contract keys, plus "tolerance_m", "summary") and
// inspection.csv, written into `dir` (created), each file atomically.
Status WriteInspection(const InspectionReport& report, const std::filesystem::path& dir);

}  // namespace plumbline
