#include "inspection_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace plumbline::app {
namespace {

Rgb Mix(const Rgb& a, const Rgb& b, double t) {
  const float f = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

std::string Printf(const char* format, double a, double b, double c = 0, double d = 0) {
  char text[160];
  std::snprintf(text, sizeof(text), format, a, b, c, d);
  return text;
}

}  // namespace

const char* DeviationClassName(DeviationClass c) {
  switch (c) {
    case DeviationClass::kWithin:
      return "within";
    case DeviationClass::kOver:
      return "over";
    case DeviationClass::kNotMeasured:
      return "not_measured";
  }
  return "?";
}

double WorstDeviation(const WindowInspection& w) {
  return std::max(std::abs(w.deviation_width_m), std::abs(w.deviation_height_m));
}

Rgb DeviationColor(double abs_deviation_m, double tolerance_m) {
  if (tolerance_m <= 0) return abs_deviation_m > 0 ? kOverEdgeRgb : kWithinZeroRgb;
  const double in_tolerances = abs_deviation_m / tolerance_m;
  if (in_tolerances <= 1) return Mix(kWithinZeroRgb, kWithinEdgeRgb, in_tolerances);
  return Mix(kOverEdgeRgb, kOverFarRgb, (in_tolerances - 1) / (kOverFarTolerances - 1));
}

InspectionColouring ColourInspection(const CadModel& cad, const InspectionReport& report) {
  InspectionColouring out;
  out.tolerance_m = report.tolerance_m;
  for (std::size_t i = 0; i < report.windows.size(); ++i) {
    const WindowInspection& w = report.windows[i];
    WindowColour c;
    c.window = i;
    std::optional<std::size_t> e = cad.FindElement(w.element);
    if (!e && !w.guid.empty()) e = cad.FindElement(w.guid);
    c.element = e ? static_cast<int>(*e) : -1;
    if (w.measured) {
      c.deviation_m = WorstDeviation(w);
      c.cls = w.flagged ? DeviationClass::kOver : DeviationClass::kWithin;
      // The flag decides the side of the scale, the deviation the place on it.
      const double shown = w.flagged
                               ? std::max(c.deviation_m, std::nextafter(report.tolerance_m, 1.0))
                               : std::min(c.deviation_m, report.tolerance_m);
      c.rgb = DeviationColor(shown, report.tolerance_m);
      out.max_deviation_m = std::max(out.max_deviation_m, c.deviation_m);
    }
    (c.cls == DeviationClass::kWithin ? out.within
     : c.cls == DeviationClass::kOver ? out.over
                                      : out.not_measured)++;
    out.windows.push_back(c);
  }
  return out;
}

const WindowColour* FindWindowColour(const InspectionColouring& colouring, int element) {
  if (element < 0) return nullptr;
  for (const WindowColour& c : colouring.windows)
    if (c.element == element) return &c;
  return nullptr;
}

std::vector<std::string> WindowFigures(const WindowInspection& w) {
  std::vector<std::string> lines;
  lines.push_back(
      Printf("design   %.3f x %.3f m (width x height)", w.design_width_m, w.design_height_m));
  if (!w.measured) {
    lines.push_back("not measured: " + (w.reason.empty() ? std::string("no view") : w.reason));
    return lines;
  }
  lines.push_back(Printf("measured %.3f x %.3f m", w.measured_width_m, w.measured_height_m));
  lines.push_back(
      Printf("width  %+.1f +- %.1f cm", 100 * w.deviation_width_m, 100 * w.sigma_width_m));
  lines.push_back(
      Printf("height %+.1f +- %.1f cm", 100 * w.deviation_height_m, 100 * w.sigma_height_m));
  lines.push_back(std::string(w.flagged ? "over tolerance" : "within tolerance") + " (" +
                  std::to_string(w.keyframes.size()) + " view" +
                  (w.keyframes.size() == 1 ? "" : "s") + ", best " + w.image + ")");
  return lines;
}

}  // namespace plumbline::app
