// Each window through a project's flights (issue 17): its state in every registered flight
// (metric/window_state.hpp) and the changes between them. The CLI's `history` and the window's
// changes list both read these.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/metric/window_state.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// One flight's window states, in the inspection's order (the model's windows), which is the same
// in every flight of a project: they share its model.
struct FlightWindowStates {
  FlightSummary flight;
  std::vector<WindowState> states;
};

// A window's change at `flight_id` from the last flight before it that saw the window: its state,
// or its size by more than the tolerance from the last flight that measured it (an empty frame
// between two glazings is seen but not measured). `keyframe` and `image` are
// its best photo in the flight of the change.
struct WindowChange {
  std::size_t window = 0;     // index into FlightWindowStates::states
  std::string element, guid;  // the window's CAD element
  std::int64_t flight_id = 0;
  std::string date, from, to;
  std::int64_t keyframe = -1;
  std::string image;
  bool sized = false;
  double width_change_m = 0, height_change_m = 0;
};

// The changes of window `window` through `flights` (by date), oldest first.
std::vector<WindowChange> WindowChanges(const std::vector<FlightWindowStates>& flights,
                                        std::size_t window, double tolerance_m);

// Every window's changes, oldest first, window by window.
std::vector<WindowChange> AllWindowChanges(const std::vector<FlightWindowStates>& flights,
                                           double tolerance_m);

// Called before each flight is inspected: its summary, its place and the count.
using FlightProgress = std::function<void(const FlightSummary&, int done, int total)>;

// Every registered flight of the project in `file` (read as `project`), opened and its window
// states classified, by date. Errors: no registered flight, a flight that does not open or whose
// inspection fails (naming it).
Result<std::vector<FlightWindowStates>> StatesOfEveryFlight(const std::filesystem::path& file,
                                                            const ProjectData& project,
                                                            const FlightProgress& progress = {});

}  // namespace plumbline
