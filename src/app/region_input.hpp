// Marking the inspection region in the 3D view (paper Figure 2a), read from ImGui's IO like the
// rest of the view input (view_input.hpp):
//   Shift+click: the element under the cursor in or out of the region.
//   Shift+drag: a box; on release every element whose outward face centre projects inside it is
//   added (Ctrl+Shift+drag: taken out).
// Not in the registration wizard's mode, whose clicks mean something else.
#pragma once

#include "app_state.hpp"
#include "controller.hpp"

namespace plumbline::app {

struct RegionInput {
  bool pressed = false;  // a Shift+left press over the 3D view, until its release
  float start_x = 0, start_y = 0;

  // True while the press is the region's (the orbit and the query must not see it).
  // `over`: the mouse is over the 3D view and ImGui does not want it.
  bool Handle(AppState& state, Controller& controller, bool over);
};

}  // namespace plumbline::app
