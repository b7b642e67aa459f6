// The script's findings commands (issue 14; script_commands.hpp, played by
// script_player_inspect.cpp): inspect_all [TOLERANCE_M], export_bcf [all], export_report,
// open_bcf PATH, drop PATH (a file dropped on the window), bcf_topic N, and the element browser's
// elements_search TEXT, elements_clear, elements_filter all|flagged|measured|not_seen,
// elements_choose NAME.
#pragma once

#include <string>

#include "script.hpp"

namespace plumbline::app {

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
std::string CheckInspectAll(const ScriptCommand& command);
std::string CheckExportBcf(const ScriptCommand& command);
std::string CheckBcfTopic(const ScriptCommand& command);
std::string CheckElementsFilter(const ScriptCommand& command);

}  // namespace plumbline::app
