// The model coloured by deviation (issue 14 item 4): after Inspect all, each window element gets
// a colour from its inspection — a scale over the larger of its width and height deviations
// (green at zero to yellow at the tolerance: within; red to purple beyond it: over), and grey when
// no view measured it. Plain data and pure functions, so that tests/app checks them on the CPU;
// the painter uploads the colours (element_colors.hpp), the panel draws the legend.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/metric/inspect.hpp"

namespace plumbline::app {

using Rgb = std::array<float, 3>;  // r g b in [0, 1]

enum class DeviationClass { kWithin, kOver, kNotMeasured };
// "within", "over", "not_measured"
const char* DeviationClassName(DeviationClass c);

// The scale's stops: within tolerance from kWithinZeroRgb (0) to kWithinEdgeRgb (the tolerance),
// over tolerance from kOverEdgeRgb (the tolerance) to kOverFarRgb (kOverFarTolerances times it,
// and beyond). Not the selection's orange (kHighlightRgb), which stays unmistakable.
inline constexpr Rgb kWithinZeroRgb = {0.10f, 0.72f, 0.28f};
inline constexpr Rgb kWithinEdgeRgb = {0.92f, 0.85f, 0.12f};
inline constexpr Rgb kOverEdgeRgb = {0.90f, 0.12f, 0.10f};
inline constexpr Rgb kOverFarRgb = {0.58f, 0.05f, 0.55f};
inline constexpr Rgb kNotMeasuredRgb = {0.42f, 0.42f, 0.47f};
inline constexpr double kOverFarTolerances = 3.0;

// The larger of |width deviation| and |height deviation|, metres: what decides the flag.
double WorstDeviation(const WindowInspection& window);
// The scale at `abs_deviation_m` for `tolerance_m` (> 0; at or below 0 every deviation is over).
Rgb DeviationColor(double abs_deviation_m, double tolerance_m);

// One inspected window as the view shows it.
struct WindowColour {
  int element = -1;        // index into CadModel::elements; -1 when the model lacks it
  std::size_t window = 0;  // index into InspectionReport::windows
  DeviationClass cls = DeviationClass::kNotMeasured;
  double deviation_m = 0;  // WorstDeviation, 0 when not measured
  Rgb rgb = kNotMeasuredRgb;
};

struct InspectionColouring {
  std::vector<WindowColour> windows;  // in the report's window order
  int within = 0, over = 0, not_measured = 0;
  double tolerance_m = 0;
  double max_deviation_m = 0;  // over the measured windows
};

// The colours of `report`'s windows on `cad` (elements found by name, then GlobalId). A window is
// over when the inspection flagged it, so that the colour and the report always agree.
InspectionColouring ColourInspection(const CadModel& cad, const InspectionReport& report);

// The colouring's entry for CAD element `element`, or nullptr.
const WindowColour* FindWindowColour(const InspectionColouring& colouring, int element);

// "design 1.200 x 1.500 m", "measured 1.382 x 1.497 m", "deviation +18.2 +- 0.4 cm width, ..."
// lines for the panel; a not-measured window's reason.
std::vector<std::string> WindowFigures(const WindowInspection& window);

}  // namespace plumbline::app
