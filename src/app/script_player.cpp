#include "script_player.hpp"

#include <imgui.h>

#include <chrono>
#include <filesystem>
#include <unordered_map>
#include <utility>

namespace plumbline::app {
namespace {

// The run function script_commands.hpp names for `name`; nullptr for none.
ScriptRunFn FindRun(const std::string& name) {
  static const std::unordered_map<std::string, ScriptRunFn> kRun = {
#define PLUMBLINE_SCRIPT_RUN(command_name, arguments, check, run) {command_name, &run},
      PLUMBLINE_SCRIPT_COMMANDS(PLUMBLINE_SCRIPT_RUN)
#undef PLUMBLINE_SCRIPT_RUN
  };
  const auto it = kRun.find(name);
  return it == kRun.end() ? nullptr : it->second;
}

}  // namespace

void ScriptPlayer::Advance(const AppState& s, Controller& c) {
  ScriptContext context{s, c, queue_};
  if (queue_.wait_frames > 0) {
    --queue_.wait_frames;
  } else if (queue_.waiting_idle) {
    // Idle for a few frames in a row: uploads done and drawn.
    queue_.idle_frames = c.Idle() ? queue_.idle_frames + 1 : 0;
    if (queue_.idle_frames >= 3) queue_.waiting_idle = false;
    if (queue_.waiting_idle && std::chrono::steady_clock::now() > queue_.idle_deadline) {
      queue_.waiting_idle = false;
      c.ReportError("script: wait_idle timed out with work still running");
    }
  } else if (!queue_.waiting_file.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(queue_.waiting_file, ec)) {
      queue_.waiting_file.clear();
    } else if (std::chrono::steady_clock::now() > queue_.file_deadline) {
      c.ReportError("script: wait_file timed out: " + queue_.waiting_file + " did not appear");
      queue_.waiting_file.clear();
    }
  } else if (queue_.then) {
    const auto [run, command] = *std::exchange(queue_.then, std::nullopt);
    run(command, context);
  } else if (next_ < commands_.size()) {
    const ScriptCommand& command = commands_[next_++];
    if (const ScriptRunFn run = FindRun(command.name)) run(command, context);
  }
}

void ScriptPlayer::BeforeNewFrame(const AppState& s, Controller& c) {
  ImGuiIO& io = ImGui::GetIO();
  if (held_key_ >= 0) {
    io.KeysDown[held_key_] = false;
    held_key_ = -1;
  }
  for (int key : held_down_) io.KeysDown[key] = false;
  held_down_.clear();
  ScriptFrame& current = queue_.current;
  current.wheel = 0;
  current.key = -1;
  current.ctrl = current.shift = current.alt = false;
  current.held.clear();
  if (queue_.frames.empty()) Advance(s, c);
  if (!queue_.frames.empty()) {
    current = queue_.frames.front();
    queue_.frames.pop_front();
  }
  io.MousePos = ImVec2(current.x, current.y);
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = current.down[b];
  io.MouseWheel = current.wheel;
  io.KeyCtrl = current.ctrl;
  io.KeyShift = current.shift;
  io.KeyAlt = current.alt;
  if (current.key >= 0) {
    io.KeysDown[current.key] = true;
    held_key_ = current.key;
  }
  for (int key : current.held) {
    io.KeysDown[key] = true;
    held_down_.push_back(key);
  }
}

ScriptPlayer::Requests ScriptPlayer::TakeRequests() {
  return std::exchange(queue_.requests, ScriptRequests{});
}

}  // namespace plumbline::app
