// Keys and mouse of the fly-through (issue 7 item 5), read from ImGui's IO after NewFrame like the
// rest of the view input (view_input.hpp), so that scripted input drives it the same way:
//   T: into the fly-through (with a textured model) and back; Esc: back.
//   W/S forward/back along the view, A/D left/right, E or Space up, Q or C down (held keys).
//   Left- or right-drag over the 3D view: look around. Wheel over the view or +/-: speed.
//   Ctrl+S still saves.
// Movement is speed times the frame's delta time (or FlyThrough::fixed_dt_s in scripts), so the
// path does not depend on the frame rate.
#pragma once

#include "app_state.hpp"
#include "controller.hpp"

namespace plumbline::app {

// Longest step a frame may take: after a stall (an upload, a slow frame) the eye must not jump.
inline constexpr double kFlyMaxDtS = 0.1;

struct FlyInput {
  bool looking = false;  // a drag that started over the 3D view

  // True when the fly-through owns the view and the keys this frame (then nothing else may read
  // them).
  bool Handle(AppState& state, Controller& controller);
};

}  // namespace plumbline::app
