// The checks of the script commands that pace a run and save its output: wait_frames, wait_idle,
// screenshot, dump_state, reset_frame_times, quit (script_commands.hpp; played by
// script_player_session.cpp).
#pragma once

#include <string>

#include "script.hpp"

namespace plumbline::app {

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
std::string CheckWaitFrames(const ScriptCommand& command);

}  // namespace plumbline::app
