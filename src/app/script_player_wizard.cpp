// The script's registration-wizard commands (script_commands.hpp): a site to register, a click
// where the 3D view shows a CAD point (a corner the wizard needs), the clicks file, and the
// wizard panel's buttons as `wizard ACTION`.
#include <unordered_map>

#include "script_context.hpp"
#include "script_wizard.hpp"

namespace plumbline::app {

void RunOpenSite(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetSiteInput(command.args[0]);
  context.controller.OpenSite(command.args[0]);
}

void RunClickModelPoint(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<double>& n = command.numbers;
  const std::optional<glm::dvec2> at = OnView3d(context.state, glm::dvec3(n[0], n[1], n[2]));
  if (!at) return context.Fail(command, "the point is outside the 3D view");
  ScriptQueue& q = context.queue;
  q.Click(q.At(static_cast<float>(at->x), static_cast<float>(at->y)), 0);
}

void RunSaveClicks(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<std::string>& a = command.args;
  context.controller.WizardSaveClicks(a.empty() ? context.state.wizard.clicks_path : a[0]);
}

void RunWizard(const ScriptCommand& command, ScriptContext& context) {
  static const std::unordered_map<std::string, ScriptRunFn> kActions = {
#define PLUMBLINE_SCRIPT_WIZARD_RUN(word, argument, check, run) {word, &run},
      PLUMBLINE_SCRIPT_WIZARD_ACTIONS(PLUMBLINE_SCRIPT_WIZARD_RUN)
#undef PLUMBLINE_SCRIPT_WIZARD_RUN
  };
  if (const auto it = kActions.find(command.args[0]); it != kActions.end())
    it->second(command, context);
}

void RunWizardActionRun(const ScriptCommand&, ScriptContext& context) {
  context.controller.WizardRun();
}

void RunWizardActionAccept(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<std::string>& a = command.args;
  context.controller.WizardAccept(a.size() > 1 ? a[1] : context.state.wizard.out_path);
}

void RunWizardActionUndo(const ScriptCommand&, ScriptContext& context) {
  context.controller.WizardUndo();
}

void RunWizardActionReset(const ScriptCommand&, ScriptContext& context) {
  context.controller.WizardReset();
}

void RunWizardActionAgain(const ScriptCommand&, ScriptContext& context) {
  context.controller.RegisterOpenProject();
}

void RunWizardActionPlace(const ScriptCommand&, ScriptContext& context) {
  context.controller.PlaceExcludedKeyframes();
}

void RunWizardActionKeyframe(const ScriptCommand& command, ScriptContext& context) {
  // The chooser's pick, by image (stored name or file name) or id; any keyframe of the map, so
  // that a script can also try one the chooser does not offer.
  const WizardState& w = context.state.wizard;
  if (!w.session) return context.Fail(command, "nothing is being registered");
  const Result<int> k = FindKeyframeIndex(w.session->map, command.args[1]);
  if (!k.ok()) return context.Fail(command, k.error().message);
  context.controller.WizardChooseKeyframe(*k);
}

void RunWizardActionCancel(const ScriptCommand&, ScriptContext& context) {
  context.controller.WizardCancel();
}

}  // namespace plumbline::app
