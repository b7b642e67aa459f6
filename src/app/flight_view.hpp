// Flights in the window (issue 17 item 5) as pure functions, so that tests/app checks them on the
// CPU: the timeline's places, the colours of window states on the model, the changes at a flight.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "inspection_view.hpp"
#include "plumbline/cad/cad_model.hpp"
#include "plumbline/metric/window_history.hpp"

namespace plumbline::app {

// The states' colours: glazed blue, frame amber, opening red, not seen grey (kNotMeasuredRgb).
inline constexpr Rgb kGlazedRgb = {0.16f, 0.50f, 0.90f};
inline constexpr Rgb kFrameRgb = {0.95f, 0.65f, 0.10f};
inline constexpr Rgb kOpeningRgb = {0.85f, 0.15f, 0.12f};
Rgb StateColor(const std::string& state);

// Each flight's place on the timeline in [0, 1]: by date, the first at 0 and the last at 1 (one
// flight: 0). Undated flights, which ListFlights puts first, are spread evenly before the dated.
std::vector<float> TimelinePositions(const std::vector<FlightSummary>& flights);

// Days since 1970-01-01 of a date YYYY-MM-DD (IsFlightDate); the caller checks the date.
int DaysOfDate(const std::string& date);

// The colours of `states` (one flight's) on `cad`, elements found by name, then GlobalId; `window`
// is the index into `states`.
std::vector<WindowColour> ColourStates(const CadModel& cad, const std::vector<WindowState>& states);

// The index into `flights` of the flight `flight_id`, or -1.
int FlightIndex(const std::vector<FlightWindowStates>& flights, std::int64_t flight_id);

// The changes found at flight `flight_id` (each since the last flight before it that saw the
// window), window by window.
std::vector<WindowChange> ChangesAtFlight(const std::vector<FlightWindowStates>& flights,
                                          std::int64_t flight_id, double tolerance_m);

}  // namespace plumbline::app
