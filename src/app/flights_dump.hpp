// The flights' part of --dump-state (issue 17 item 5; docs/workstation.md, "Scripts").
#pragma once

#include <nlohmann/json.hpp>

#include "app_state.hpp"

namespace plumbline::app {

// {"flights": [{"id", "date", "keyframes", "registered", "timeline"}], "chosen", "chosen_date",
//  "switching", "opening_flights", "flights_open", "states_running", "states_done",
//  "states_total", "states": [{"flight", "date", "windows": [{"element", "state", "confidence",
//  "keyframe", "width_m", "height_m"}]}], "colours": [{"element", "name", "state", "rgb"}],
//  "changes": [{"element", "flight", "date", "from", "to", "keyframe", "image", "sized",
//  "width_change_m", "height_change_m"}], "then_and_now": [{"flight", "date", "keyframe", "image",
//  "whole", "pixels_per_metre", "state", "ready", "error"}]}
nlohmann::json FlightsJson(const AppState& state);

}  // namespace plumbline::app
