// The script's 3D-view commands (script_commands.hpp): the mode buttons, the layer checkboxes and
// the Focus action, through the Controller as the widgets do.
#include "script_context.hpp"
#include "script_view.hpp"

namespace plumbline::app {

void RunMode(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetMode(ModeFromName(command.args[0]));
}

void RunToggle(const ScriptCommand& command, ScriptContext& context) {
  bool Layers::*layer = LayerByName(command.args[0]);
  if (!layer) return context.Fail(command, "no layer '" + command.args[0] + "'");
  context.controller.SetLayer(layer, command.args[1] == "on");
}

void RunLookAtElement(const ScriptCommand& command, ScriptContext& context) {
  if (!context.controller.FocusOnElement(command.args[0]))
    context.Fail(command, "no element '" + command.args[0] + "'");
}

}  // namespace plumbline::app
