// The paper's experiment (section 6, Tables 1-3, Figure 6) reproduced on a site with ground truth:
// windows measured along their four edges (top and bottom widths, left and right heights) from
// simulated clicks on their as-built corners in their best view, by the paper's method and by the
// plane method, then compared: means, Welch two-sample t-tests, a two-factor ANOVA with
// replication (distributions from Boost.Math), MSE and standard deviations.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct WindowTruthInput {
  std::string element;
  std::array<Eigen::Vector3d, 4> asbuilt_corners;  // TL, TR, BR, BL, CAD frame
  double asbuilt_width_m = 0, asbuilt_height_m = 0;
};

struct ExperimentOptions {
  double click_noise_px = 1.0;
  std::uint64_t seed = 42;
  int max_windows = 15;        // the paper measured 15 windows
  std::string element_prefix;  // e.g. "IfcWindow_S" for the south facade; empty = all
  // The plane method's clicks go through the magnifier's corner snap (metric/corner_snap.hpp)
  // first, as the workstation does; the paper's method keeps the raw clicks.
  bool snap_plane_clicks = false;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct ExperimentSample {
  std::string method;  // "paper" or "plane"
  std::string element;
  bool width = true;  // width (top/bottom edge) or height (left/right edge)
  double measured_m = 0, actual_m = 0;
};

struct MethodStats {
  double mse_cm2 = 0, mean_width_m = 0, mean_height_m = 0;
  double std_width_cm = 0, std_height_cm = 0, std_combined_cm = 0;  // of the errors
};

struct WelchTest {
  double t = 0, df = 0, t_critical = 0, p_two_tail = 0;
};

struct AnovaRow {
  std::string source;
  double ss = 0, df = 0, ms = 0, f = 0, p = 0, f_critical = 0;
};

struct ExperimentReport {
  bool ok = false;
  std::string error;
  int windows = 0;
  std::vector<ExperimentSample> samples;
  MethodStats paper, plane;
  WelchTest t_width, t_height;  // paper vs plane
  std::vector<AnovaRow> anova;  // Sample (method), Width/Height, Interaction, Within
  double alpha = 0.01;
};

// `true_cam_from_cad` (per keyframe, index-aligned with the project's map) projects the truth
// corners to make the clicks; the measurements use only the registered database.
ExperimentReport RunPaperExperiment(const SpatialDatabase& db,
                                    const std::vector<WindowTruthInput>& windows,
                                    const std::vector<Rigid3d>& true_cam_from_cad,
                                    const ExperimentOptions& options);

// The statistics alone, on given samples (exposed for tests with known answers).
void ComputeExperimentStatistics(ExperimentReport& report);
WelchTest WelchTTest(const std::vector<double>& a, const std::vector<double>& b, double alpha);

// Figure 6: measured against actual, per method, as a PNG.
Status WriteFigure6(const ExperimentReport& report, const std::filesystem::path& png);

}  // namespace plumbline
