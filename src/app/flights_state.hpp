// The AppState's part for flights over time (issue 17 item 5): the open project's flights on a
// timeline, each window's state in every flight (metric/window_history.hpp) once computed, the
// model coloured by the chosen flight's states, the changes since the previous flight, and the
// selected window as every flight shows it ("then and now"). Plain data; the Controller's actions
// change it (controller_flights.cpp), the panels draw it (panel_flights.cpp).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "inspection_view.hpp"
#include "plumbline/metric/window_history.hpp"
#include "plumbline/project/project.hpp"

namespace plumbline::app {

// The selected window's best view in one flight.
struct FlightThumbnail {
  std::int64_t flight_id = 0;
  std::string date;
  std::int64_t keyframe = -1;  // a keyframe id of that flight; -1: no view shows the window
  std::string image;           // its image file
  double pixels_per_metre = 0;
  bool whole = false;
  std::string state;  // the window's state in that flight, once the states are computed
  bool ready = false;
  std::string error;
  int width = 0, height = 0;  // of the thumbnail texture
};

struct FlightsView {
  std::vector<FlightSummary> flights;  // ListFlights of the open project, by date
  std::int64_t chosen = 0;             // the flight shown (the project's flight_id)
  bool switching = false;              // a flight chosen, its project opening

  // Every registered flight opened (its own SpatialDatabase; the chosen one is AppState::db),
  // for "then and now" and the states.
  bool opening_flights = false;
  std::vector<std::shared_ptr<const SpatialDatabase>> flight_dbs;  // by date, as `flights`

  // The file and revision the flights were opened and the states computed from.
  std::string file_path, file_revision;

  // Window states (the "Window states" button).
  bool states_running = false;
  int states_done = 0, states_total = 0;
  std::vector<FlightWindowStates> states;  // by date; empty until computed
  std::uint64_t revision = 0;  // bumps when the states or the chosen flight change (repaint)
  std::vector<WindowColour> colouring;  // the chosen flight's states on the model
  std::vector<WindowChange> changes;    // at the chosen flight, since the flight before it
  double tolerance_m = 0.05;            // a size change beyond it is a change

  std::vector<FlightThumbnail> then_and_now;  // of the selection, by date

  // The chosen flight's date, or "flight N" when it has none.
  std::string chosen_date() const {
    for (const FlightSummary& f : flights)
      if (f.flight_id == chosen)
        return f.date.empty() ? "flight " + std::to_string(chosen) : f.date;
    return {};
  }
};

}  // namespace plumbline::app
