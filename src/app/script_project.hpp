// The script's project and file commands (script_commands.hpp; played by
// script_player_project.cpp): open, open_recent, File > New project, the folder browser and
// Locate... The paths of new_project, browse and relink are single words (no spaces); open,
// browse_click and browse_double take the rest of the line.
#pragma once

#include <string>

#include "script.hpp"

namespace plumbline::app {

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
std::string CheckOpenRecent(const ScriptCommand& command);
std::string CheckBrowse(const ScriptCommand& command);
std::string CheckRelink(const ScriptCommand& command);

}  // namespace plumbline::app
