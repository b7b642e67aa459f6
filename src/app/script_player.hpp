// Plays a parsed script (script.hpp) frame by frame: each command becomes the mouse position,
// button, wheel and key state of one or more frames, written into ImGui's IO after the platform
// backend's NewFrame, so that the panels and the 3D-view handler see scripted input exactly as
// they see a person's. Commands that act on the UI by name (search, open, toggle, mode,
// show_view) call the same Controller action as the widget does.
#pragma once

#include <chrono>
#include <deque>
#include <string>
#include <vector>

#include "app_state.hpp"
#include "controller.hpp"
#include "script.hpp"

namespace plumbline::app {

class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}

  // Call between the backend's NewFrame and ImGui::NewFrame.
  void BeforeNewFrame(AppState& state, Controller& controller);

  // What the frame just rendered must save (before the swap), and whether to stop after it.
  struct Requests {
    std::vector<std::string> screenshots, dumps;
    bool quit = false;
  };
  Requests TakeRequests();
  bool finished() const { return next_ >= commands_.size() && frames_.empty() && wait_frames_ == 0 && !waiting_idle_; }

 private:
  struct Frame {
    float x = 0, y = 0;
    bool down[3] = {false, false, false};
    float wheel = 0;
    int key = -1;  // GLFW key code pressed this frame
    bool ctrl = false, shift = false, alt = false;
    std::vector<int> held;  // GLFW keys down during this frame (hold)
  };
  void Execute(const ScriptCommand& command, AppState& state, Controller& controller);
  // The region, texturing and fly-through commands (script_region_fly.hpp); false for others.
  bool ExecuteRegionFly(const ScriptCommand& command, AppState& state, Controller& controller);
  // New project, the browser, Locate and the clicks file (script_project.hpp); false for others.
  bool ExecuteProject(const ScriptCommand& command, AppState& state, Controller& controller);
  // wizard run|accept [PATH]|undo|reset|again|place|keyframe NAME|cancel (script_project.hpp);
  // false for other commands.
  bool ExecuteWizard(const ScriptCommand& command, AppState& state, Controller& controller);
  void Click(float x, float y, int button);
  void Fail(const ScriptCommand& command, const std::string& why, Controller& controller);

  std::vector<ScriptCommand> commands_;
  std::size_t next_ = 0;
  std::deque<Frame> frames_;
  Frame current_;  // the mouse stays where the last frame left it
  int wait_frames_ = 0;
  bool waiting_idle_ = false;
  int idle_frames_ = 0;
  std::chrono::steady_clock::time_point idle_deadline_;
  int held_key_ = -1;
  std::vector<int> held_down_;  // the keys of the last frame's `held`, released before the next
  Requests requests_;
};

}  // namespace plumbline::app
