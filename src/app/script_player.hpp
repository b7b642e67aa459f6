// Plays a parsed script (script.hpp) frame by frame: each command becomes the mouse position,
// button, wheel and key state of one or more frames, written into ImGui's IO after the platform
// backend's NewFrame, so that the panels and the 3D-view handler see scripted input exactly as
// they see a person's. Commands that act on the UI by name (search, open, toggle, mode,
// show_view, ...) call the same Controller action as the widget does. Each command runs the
// function script_commands.hpp names for it (script_player_<concept>.cpp).
#pragma once

#include <string>
#include <vector>

#include "app_state.hpp"
#include "controller.hpp"
#include "script.hpp"
#include "script_context.hpp"

namespace plumbline::app {

class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}

  // Call between the backend's NewFrame and ImGui::NewFrame.
  void BeforeNewFrame(const AppState& state, Controller& controller);

  // What the frame just rendered must save (before the swap), and whether to stop after it.
  using Requests = ScriptRequests;
  Requests TakeRequests();
  bool finished() const {
    return next_ >= commands_.size() && !queue_.then && queue_.frames.empty() &&
           queue_.wait_frames == 0 && !queue_.waiting_idle && queue_.waiting_file.empty();
  }

 private:
  // With no frames left to play: a wait, else the next step of the script.
  void Advance(const AppState& state, Controller& controller);

  std::vector<ScriptCommand> commands_;
  std::size_t next_ = 0;
  ScriptQueue queue_;
  int held_key_ = -1;
  std::vector<int> held_down_;  // the keys of the last frame's `held`, released before the next
};

}  // namespace plumbline::app
