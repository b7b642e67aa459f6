// What a script command's run function (script_commands.hpp) works with: the state to read, the
// Controller that changes it (controller.hpp: the player never writes the state), and the
// player's queue of input frames, waits and requests. The run functions are declared here from
// the table and defined by concept in script_player_<concept>.cpp.
#pragma once

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "app_state.hpp"
#include "controller.hpp"
#include "plumbline/util/result.hpp"
#include "script.hpp"
#include "script_commands.hpp"

namespace plumbline::app {

// One frame of scripted input: what ImGui's IO holds while the frame is built.
struct ScriptFrame {
  float x = 0, y = 0;  // the mouse, window pixels
  bool down[3] = {false, false, false};
  float wheel = 0;
  int key = -1;  // GLFW key code pressed this frame
  bool ctrl = false, shift = false, alt = false;
  std::vector<int> held;  // GLFW keys down during this frame (hold)
};

// What the frame just rendered must save (before the swap), and whether to stop after it.
struct ScriptRequests {
  std::vector<std::string> screenshots, dumps;
  bool quit = false;
};

struct ScriptContext;
using ScriptRunFn = void (*)(const ScriptCommand& command, ScriptContext& context);

// The player's work to come: run functions add to it, ScriptPlayer::BeforeNewFrame plays it.
struct ScriptQueue {
  std::deque<ScriptFrame> frames;
  ScriptFrame current;  // the frame being played; new frames start from it (the mouse stays put)
  int wait_frames = 0;
  bool waiting_idle = false;
  int idle_frames = 0;
  std::chrono::steady_clock::time_point idle_deadline;
  // wait_file: frames go on until this file exists (another program's signal, in tests), at most
  // until file_deadline.
  std::string waiting_file;
  std::chrono::steady_clock::time_point file_deadline;
  ScriptRequests requests;
  // Runs before the script's next line, once the frames are played: the half of a command that
  // needs the state its first half's frames led to (click_image).
  std::optional<std::pair<ScriptRunFn, ScriptCommand>> then;

  // `current` with the mouse at (x, y).
  ScriptFrame At(float x, float y) const;
  // Hover at `at`, press `button` (0 left, 1 right, 2 middle), release: three frames, so that
  // each is seen.
  void Click(ScriptFrame at, int button);
  // Press `button` at (x1, y1), `steps` frames on to (x2, y2), release; the keys and modifiers
  // of `f` throughout.
  void Drag(ScriptFrame f, double x1, double y1, double x2, double y2, int button, int steps);
};

struct ScriptContext {
  const AppState& state;
  Controller& controller;
  ScriptQueue& queue;

  // The banner shows why `command` could not act, naming its line; the script goes on.
  void Fail(const ScriptCommand& command, const std::string& why) const;
};

// Where a CAD point shows in this frame's 3D view (window pixels); nullopt outside it.
std::optional<glm::dvec2> OnView3d(const AppState& state, const glm::dvec3& p_in_cad);
// Where the outward face centre of the element named `name` shows in the 3D view; an error when
// no project is open, the model has no such element or the centre is outside the view.
Result<glm::dvec2> ElementOnView3d(const AppState& state, const std::string& name);

// clang-format off
#define PLUMBLINE_SCRIPT_DECLARE_RUN(name, arguments, check, run) \
  void run(const ScriptCommand& command, ScriptContext& context);
PLUMBLINE_SCRIPT_COMMANDS(PLUMBLINE_SCRIPT_DECLARE_RUN)
PLUMBLINE_SCRIPT_WIZARD_ACTIONS(PLUMBLINE_SCRIPT_DECLARE_RUN)
#undef PLUMBLINE_SCRIPT_DECLARE_RUN
// clang-format on

}  // namespace plumbline::app
