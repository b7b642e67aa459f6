// The script's findings commands (script_commands.hpp): Inspect all, Export BCF and Report, BCF
// read back (File > Open, a drop, a topic), the element browser; each calls the Controller action
// the window's widget calls.
#include "script_context.hpp"

namespace plumbline::app {

void RunInspectAll(const ScriptCommand& command, ScriptContext& context) {
  const InspectAllState& in = context.state.inspect;
  const double tolerance_m = command.numbers.empty() ? in.tolerance_m : command.numbers[0];
  context.controller.SetInspectOptions(tolerance_m, in.bcf_every_measured);
  context.controller.InspectAll();
}

void RunExportBcf(const ScriptCommand& command, ScriptContext& context) {
  // The "BCF: all measured" checkbox as the command says, then the button.
  context.controller.SetInspectOptions(context.state.inspect.tolerance_m, !command.args.empty());
  context.controller.ExportBcf();
}

void RunExportReport(const ScriptCommand&, ScriptContext& context) {
  context.controller.ExportReport();
}

void RunOpenBcf(const ScriptCommand& command, ScriptContext& context) {
  context.controller.OpenBcf(command.args[0]);
}

void RunDrop(const ScriptCommand& command, ScriptContext& context) {
  context.controller.OpenFile(command.args[0]);
}

void RunBcfTopic(const ScriptCommand& command, ScriptContext& context) {
  const BcfView& b = context.state.bcf;
  const std::size_t count = b.archive ? b.archive->topics.size() : 0;
  const auto i = static_cast<std::size_t>(command.numbers[0]);
  if (i >= count)
    return context.Fail(command, "the open BCF has " + std::to_string(count) + " topics");
  context.controller.ChooseBcfTopic(static_cast<int>(i));
}

void RunElementsSearch(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetElementSearch(command.args[0]);
}

void RunElementsClear(const ScriptCommand&, ScriptContext& context) {
  context.controller.SetElementSearch("");
  context.controller.SetElementFilter(ElementFilter::kAll);
}

void RunElementsFilter(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetElementFilter(*ElementFilterFromName(command.args[0]));
}

void RunElementsChoose(const ScriptCommand& command, ScriptContext& context) {
  const AppState& s = context.state;
  if (s.db)
    for (const ElementGroup& g : s.elements.groups)
      for (int e : g.elements)
        if (s.db->cad().elements[e].name == command.args[0])
          return context.controller.ChooseElement(e);
  context.Fail(command, "the element browser lists no '" + command.args[0] + "'");
}

}  // namespace plumbline::app
