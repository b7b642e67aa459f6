// Mouse and keyboard for the 3D view and the app-wide shortcuts, read from ImGui's IO after
// NewFrame (real and scripted input arrive the same way) and only where ImGui does not want them.
//   3D view: left-drag orbits, right/middle-drag pans, wheel zooms, a left click queries.
//   Keys: Ctrl+S save, F fit, M inspect/measure, Escape cancels a measurement or the selection.
//   Shift+click / Shift+drag: the inspection region (region_input.hpp); T: the fly-through
//   (fly_input.hpp).
#pragma once

#include "app_state.hpp"
#include "controller.hpp"
#include "fly_input.hpp"
#include "region_input.hpp"

namespace plumbline::app {

struct ViewInput {
  bool pressed_in_view[3] = {false, false, false};  // the press started over the 3D view
  FlyInput fly_input;        // T: the fly-through, which then takes the view's input
  RegionInput region_input;  // Shift+click / Shift+drag: the inspection region

  void Handle(AppState& state, Controller& controller);
};

}  // namespace plumbline::app
