// The script's mouse and keys (script_commands.hpp): frames of the same mouse, wheel and key state
// a person would produce.
#include <algorithm>

#include "script_context.hpp"
#include "script_input.hpp"

namespace plumbline::app {

void RunMove(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<double>& n = command.numbers;
  context.queue.frames.push_back(
      context.queue.At(static_cast<float>(n[0]), static_cast<float>(n[1])));
}

void RunClick(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<double>& n = command.numbers;
  ScriptQueue& q = context.queue;
  q.Click(q.At(static_cast<float>(n[0]), static_cast<float>(n[1])), MouseButton(command.args));
}

void RunDrag(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<double>& n = command.numbers;
  const int steps = n.size() > 4 ? std::max(1, static_cast<int>(n[4])) : 10;
  context.queue.Drag(context.queue.current, n[0], n[1], n[2], n[3], MouseButton(command.args),
                     steps);
}

void RunScroll(const ScriptCommand& command, ScriptContext& context) {
  ScriptFrame f = context.queue.current;
  f.wheel = static_cast<float>(command.numbers[0]);
  context.queue.frames.push_back(f);
}

void RunKey(const ScriptCommand& command, ScriptContext& context) {
  ScriptFrame f = context.queue.current;
  f.key = ParseKey(command.args[0], &f.ctrl, &f.shift, &f.alt);
  if (f.key < 0) return context.Fail(command, "unknown key '" + command.args[0] + "'");
  context.queue.frames.push_back(f);
}

void RunHold(const ScriptCommand& command, ScriptContext& context) {
  ScriptFrame f = context.queue.current;
  f.held = ParseHoldKeys(command.args[0]);
  for (int i = 0; i < static_cast<int>(command.numbers[0]); ++i) context.queue.frames.push_back(f);
}

}  // namespace plumbline::app
