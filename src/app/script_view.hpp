// The script's 3D-view commands (script_commands.hpp; played by script_player_view.cpp): the mode
// buttons, the layer checkboxes by name, and their checks.
#pragma once

#include <string>

#include "app_state.hpp"
#include "script.hpp"

namespace plumbline::app {

// mode's word (inspect, measure, register; checked when parsed) as the Mode.
Mode ModeFromName(const std::string& name);

// toggle's LAYER (points frustums edges outline windows snap deviation) as the member of Layers;
// nullptr for another name (the player reports it when the command runs).
bool Layers::*LayerByName(const std::string& name);

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
std::string CheckMode(const ScriptCommand& command);
std::string CheckToggle(const ScriptCommand& command);

}  // namespace plumbline::app
