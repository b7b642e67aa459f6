// The script's mouse and keys (script_commands.hpp; played by script_player_input.cpp): buttons
// and key names as GLFW codes, and the checks of click, drag and hold.
#pragma once

#include <string>
#include <vector>

#include "script.hpp"

namespace plumbline::app {

// The button a click or drag names among its words: 0 left (the default), 1 right, 2 middle.
int MouseButton(const std::vector<std::string>& words);

// A key command's NAME ("ctrl+s", "escape", "f", ...) as a GLFW key code, setting the modifiers
// it names; -1 when unknown (the player reports it when the command runs).
int ParseKey(std::string name, bool* ctrl, bool* shift, bool* alt);

// GLFW key codes of a hold's KEYS (comma-separated: a-z, 0-9, space, plus, minus); empty when one
// is unknown.
std::vector<int> ParseHoldKeys(const std::string& keys);

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
std::string CheckMouseButton(const ScriptCommand& command);  // click, drag
std::string CheckHold(const ScriptCommand& command);

}  // namespace plumbline::app
