// Script commands of the inspection region, texturing and the fly-through (docs/workstation.md,
// "Scripts"); played by ScriptPlayer::ExecuteRegionFly (script_player_region_fly.cpp):
//
//   region_click NAME          Shift+click where the element's outward face centre projects
//   region_box X1 Y1 X2 Y2 [remove]   Shift+drag (Ctrl+Shift+drag: remove) a box in the 3D view
//   region_clear               the Clear region button
//   texture [TEXEL_M] [ortho|paper]   the Texture region button (texel size in metres)
//   fly_dt SECONDS             fixed time step of fly frames (0: the measured frame time)
//   fly_speed M_PER_S          the fly-through's speed
//   fly_to X Y Z YAW_DEG PITCH_DEG    put the fly camera there (CAD frame, metres; while flying)
//   hold KEYS FRAMES           keys held down for that many frames, e.g. "hold w 20", "hold w,d 5"
#pragma once

#include <string>

#include "script.hpp"

namespace plumbline::app {

// Empty when the command's arguments make sense (after the generic count check in ParseScript);
// otherwise why not. Commands that are not these pass.
std::string CheckRegionFlyCommand(const ScriptCommand& command);

// GLFW key codes of a hold's KEYS (comma-separated: a-z, 0-9, space, plus, minus); empty when one
// is unknown.
std::vector<int> ParseHoldKeys(const std::string& keys);

}  // namespace plumbline::app
