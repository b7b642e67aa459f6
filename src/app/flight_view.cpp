#include "flight_view.hpp"

#include <algorithm>

namespace plumbline::app {

Rgb StateColor(const std::string& state) {
  if (state == "glazed") return kGlazedRgb;
  if (state == "frame") return kFrameRgb;
  if (state == "opening") return kOpeningRgb;
  return kNotMeasuredRgb;
}

int DaysOfDate(const std::string& date) {
  // days_from_civil, after H. Hinnant, "chrono-Compatible Low-Level Date Algorithms".
  int y = std::stoi(date.substr(0, 4));
  const int m = std::stoi(date.substr(5, 2)), d = std::stoi(date.substr(8, 2));
  y -= m <= 2;
  const int era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

std::vector<float> TimelinePositions(const std::vector<FlightSummary>& flights) {
  std::vector<float> out(flights.size(), 0.0f);
  if (flights.size() < 2) return out;
  std::vector<std::size_t> dated;
  for (std::size_t i = 0; i < flights.size(); ++i)
    if (IsFlightDate(flights[i].date)) dated.push_back(i);
  const std::size_t undated = flights.size() - dated.size();
  // Undated flights take the first part of the line, one step each; the dated the rest, by day.
  const float step = 1.0f / static_cast<float>(flights.size() - 1);
  for (std::size_t i = 0; i < flights.size(); ++i)
    if (!IsFlightDate(flights[i].date)) out[i] = step * static_cast<float>(i);
  if (dated.empty()) return out;
  const float start = undated == 0 ? 0.0f : step * static_cast<float>(undated);
  const int first = DaysOfDate(flights[dated.front()].date);
  const int span = DaysOfDate(flights[dated.back()].date) - first;
  for (std::size_t i : dated)
    out[i] = span == 0 ? start
                       : start + (1.0f - start) *
                                     static_cast<float>(DaysOfDate(flights[i].date) - first) /
                                     static_cast<float>(span);
  return out;
}

std::vector<WindowColour> ColourStates(const CadModel& cad,
                                       const std::vector<WindowState>& states) {
  std::vector<WindowColour> out;
  for (std::size_t i = 0; i < states.size(); ++i) {
    WindowColour c;
    c.window = i;
    std::optional<std::size_t> e = cad.FindElement(states[i].element);
    if (!e && !states[i].guid.empty()) e = cad.FindElement(states[i].guid);
    c.element = e ? static_cast<int>(*e) : -1;
    c.rgb = StateColor(states[i].state);
    out.push_back(c);
  }
  return out;
}

int FlightIndex(const std::vector<FlightWindowStates>& flights, std::int64_t flight_id) {
  for (std::size_t i = 0; i < flights.size(); ++i)
    if (flights[i].flight.flight_id == flight_id) return static_cast<int>(i);
  return -1;
}

std::vector<WindowChange> ChangesAtFlight(const std::vector<FlightWindowStates>& flights,
                                          std::int64_t flight_id, double tolerance_m) {
  std::vector<WindowChange> out;
  for (WindowChange& c : AllWindowChanges(flights, tolerance_m))
    if (c.flight_id == flight_id) out.push_back(std::move(c));
  return out;
}

}  // namespace plumbline::app
