// The script's flights commands (script_commands.hpp): the timeline's choice of flight, Window
// states, a click on a listed change; each calls the Controller action the Flights section calls.
#include "script_context.hpp"

namespace plumbline::app {

void RunFlight(const ScriptCommand& command, ScriptContext& context) {
  context.controller.ChooseFlight(command.args[0]);
}

void RunWindowStates(const ScriptCommand&, ScriptContext& context) {
  context.controller.ComputeWindowStates();
}

void RunFlightChange(const ScriptCommand& command, ScriptContext& context) {
  const std::size_t count = context.state.flights.changes.size();
  const double n = command.numbers[0];
  if (n < 0 || n >= static_cast<double>(count))
    return context.Fail(command, "the chosen flight lists " + std::to_string(count) + " changes");
  context.controller.ChooseChange(static_cast<std::size_t>(n));
}

}  // namespace plumbline::app
