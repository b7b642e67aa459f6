// The script's inspection-region, texturing and fly-through commands (script_commands.hpp;
// played by script_player_region_fly.cpp): their checks.
#pragma once

#include <string>

#include "script.hpp"

namespace plumbline::app {

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
std::string CheckRegionBox(const ScriptCommand& command);
std::string CheckTexture(const ScriptCommand& command);  // texel size in metres, method
std::string CheckFlyDt(const ScriptCommand& command);
std::string CheckFlySpeed(const ScriptCommand& command);
std::string CheckFlyTo(const ScriptCommand& command);  // the pitch, as the fly camera allows

}  // namespace plumbline::app
