// The script's inspection-region, texturing and fly-through commands (script_commands.hpp).
// Marking the region goes through the real input path (Shift+click and Shift+drag frames that
// RegionInput reads); held keys (hold, script_player_input.cpp) reach FlyInput as ImGui key state.
#include "script_context.hpp"

namespace plumbline::app {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

void RunRegionClick(const ScriptCommand& command, ScriptContext& context) {
  const Result<glm::dvec2> at = ElementOnView3d(context.state, command.args[0]);
  if (!at.ok()) return context.Fail(command, at.error().message);
  ScriptFrame f = context.queue.At(static_cast<float>(at->x), static_cast<float>(at->y));
  f.shift = true;
  context.queue.Click(f, 0);
}

void RunRegionBox(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<double>& n = command.numbers;
  ScriptFrame f = context.queue.current;
  f.shift = true;
  f.ctrl = !command.args.empty();  // remove
  context.queue.Drag(f, n[0], n[1], n[2], n[3], 0, 8);
}

void RunRegionClear(const ScriptCommand&, ScriptContext& context) {
  context.controller.ClearRegion();
}

void RunTexture(const ScriptCommand& command, ScriptContext& context) {
  // The panel's fields change first, as a person sets them before pressing the button.
  const Texturing& t = context.state.texturing;
  const std::vector<double>& n = command.numbers;
  const std::vector<std::string>& a = command.args;
  context.controller.SetTexturingOptions(n.empty() ? t.texel_size_m : n[0],
                                         a.empty() ? t.paper_method : a[0] == "paper");
  if (t.running) return context.Fail(command, "a texturing run is in progress");
  context.controller.StartTexturing();
}

void RunFlyDt(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetFlyTimeStep(command.numbers[0]);
}

void RunFlySpeed(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetFlySpeed(command.numbers[0]);
}

void RunFlyTo(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<double>& n = command.numbers;
  if (!context.state.fly.active) return context.Fail(command, "not flying (key t, after texture)");
  context.controller.SetFlyPose(glm::dvec3(n[0], n[1], n[2]), n[3] * kDegToRad, n[4] * kDegToRad);
}

}  // namespace plumbline::app
