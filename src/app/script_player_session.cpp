// The script commands that pace a run and save its output (script_commands.hpp): waits, the
// screenshot and state-dump requests the app serves after the frame is drawn, quit.
#include <chrono>

#include "script_context.hpp"

namespace plumbline::app {

void RunWaitFrames(const ScriptCommand& command, ScriptContext& context) {
  context.queue.wait_frames = static_cast<int>(command.numbers[0]);
}

void RunWaitIdle(const ScriptCommand& command, ScriptContext& context) {
  ScriptQueue& q = context.queue;
  q.waiting_idle = true;
  q.idle_frames = 0;
  const double seconds = command.numbers.empty() ? 300.0 : command.numbers[0];
  q.idle_deadline = std::chrono::steady_clock::now() +
                    std::chrono::milliseconds(static_cast<long long>(1000 * seconds));
}

void RunWaitFile(const ScriptCommand& command, ScriptContext& context) {
  context.queue.waiting_file = command.args[0];
  context.queue.file_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
}

void RunScreenshot(const ScriptCommand& command, ScriptContext& context) {
  context.queue.requests.screenshots.push_back(command.args[0]);
}

void RunDumpState(const ScriptCommand& command, ScriptContext& context) {
  context.queue.requests.dumps.push_back(command.args[0]);
}

void RunResetFrameTimes(const ScriptCommand&, ScriptContext& context) {
  context.controller.ResetFrameTimes();
}

void RunQuit(const ScriptCommand&, ScriptContext& context) { context.queue.requests.quit = true; }

}  // namespace plumbline::app
