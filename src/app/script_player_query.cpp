// The script's model queries (script_commands.hpp): a click on an element where the 3D view shows
// it (the real click-to-query path), and the element search box.
#include "script_context.hpp"

namespace plumbline::app {

void RunClickModelElement(const ScriptCommand& command, ScriptContext& context) {
  const Result<glm::dvec2> at = ElementOnView3d(context.state, command.args[0]);
  if (!at.ok()) return context.Fail(command, at.error().message);
  ScriptQueue& q = context.queue;
  q.Click(q.At(static_cast<float>(at->x), static_cast<float>(at->y)), 0);
}

void RunSearch(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetSearchInput(command.args[0]);
  context.controller.QueryByName(command.args[0]);
}

}  // namespace plumbline::app
