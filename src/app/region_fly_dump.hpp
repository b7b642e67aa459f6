// The region's, the texturing's and the fly-through's parts of --dump-state (docs/workstation.md,
// "State dump"), in their own file so that state_dump.cpp only lists them.
#pragma once

#include <nlohmann/json.hpp>

#include "app_state.hpp"

namespace plumbline::app {

// {"elements": [names in region order], "indices": [...], "unsaved": bool}
nlohmann::json RegionJson(const AppState& state);
// {"running", "stage", "done", "total", "seconds", "has_model", "planes", "failed_planes",
//  "atlas": [w, h], "coverage", "run_seconds", "region_size", "texel_size_m", "method"}
nlohmann::json TexturingJson(const AppState& state);
// {"active", "eye", "yaw_rad", "pitch_rad", "fov_y_rad", "near_m", "far_m", "speed_m_per_s",
//  "fixed_dt_s", "viewport", "view_from_cad", "clip_from_cad" (column-major, as view_camera's)}:
// the camera the fly-through draws with (the last pose when not active).
nlohmann::json FlyJson(const AppState& state);

}  // namespace plumbline::app
