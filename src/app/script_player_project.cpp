// ScriptPlayer's New project, browser, Locate and clicks-file commands (script_project.hpp): each
// calls the Controller action the window's widget calls.
#include "file_browser.hpp"
#include "script_player.hpp"
#include "script_project.hpp"

namespace plumbline::app {

bool ScriptPlayer::ExecuteProject(const ScriptCommand& cmd, AppState& s, Controller& c) {
  const std::string& name = cmd.name;
  const std::vector<std::string>& a = cmd.args;
  // The command was this file's, though it could not act: the error names the script line.
  auto fail = [&](const std::string& why) {
    Fail(cmd, why, c);
    return true;
  };
  if (name == "file_new") {
    c.ShowNewProject();
  } else if (name == "new_project") {
    c.ShowNewProject();
    NewProjectForm& f = s.dialogs.new_project.form;
    f.model = a[0];
    f.images = a[1];
    f.use_colmap = a[2] == "colmap";
    f.map = f.use_colmap ? std::string() : a[2];
    f.project = a[3];
    c.CreateProject();
  } else if (name == "new_project_cancel") {
    if (!s.dialogs.new_project.creating) return fail("no new project is being created");
    c.CancelCreateProject();
  } else if (name == "browse") {
    c.Browse(*BrowseFieldFromName(a[0]), a.size() > 1 ? a[1] : std::string());
  } else if (name == "browse_click" || name == "browse_double") {
    const FileBrowser& b = s.dialogs.browser;
    if (!b.open) return fail("no browser is open");
    bool listed = false;
    for (const BrowserEntry& e : b.entries) listed = listed || e.name == a[0];
    if (!listed) return fail("'" + a[0] + "' is not listed in " + b.folder);
    if (name == "browse_click") {
      c.BrowserClick(a[0]);
    } else {
      c.BrowserDoubleClick(a[0]);
    }
  } else if (name == "browse_choose") {
    if (!s.dialogs.browser.open) return fail("no browser is open");
    c.BrowserChoose();
  } else if (name == "relink") {
    c.Relink(a[0], a[1]);
  } else if (name == "save_clicks") {
    c.WizardSaveClicks(a.empty() ? s.wizard.clicks_path : a[0]);
  } else if (name == "open_recent") {
    const std::size_t i = static_cast<std::size_t>(cmd.numbers[0]);
    if (i >= s.dialogs.recent.size())
      return fail("there are " + std::to_string(s.dialogs.recent.size()) + " recent projects");
    c.OpenRecent(i);
  } else {
    return false;
  }
  return true;
}

bool ScriptPlayer::ExecuteWizard(const ScriptCommand& cmd, AppState& s, Controller& c) {
  if (cmd.name != "wizard") return false;
  const std::string& what = cmd.args[0];
  if (what == "run") {
    c.WizardRun();
  } else if (what == "accept") {
    c.WizardAccept(cmd.args.size() > 1 ? cmd.args[1] : s.wizard.out_path);
  } else if (what == "undo") {
    c.WizardUndo();
  } else if (what == "reset") {
    c.WizardReset();
  } else if (what == "again") {
    c.RegisterOpenProject();
  } else if (what == "place") {
    c.PlaceExcludedKeyframes();
  } else if (what == "cancel") {
    c.WizardCancel();
  } else if (what == "keyframe") {
    // The chooser's pick, by image (stored name or file name) or id; any keyframe of the map, so
    // that a script can also try one the chooser does not offer.
    if (!s.wizard.session) {
      Fail(cmd, "nothing is being registered", c);
      return true;
    }
    const Result<int> k = FindKeyframeIndex(s.wizard.session->map, cmd.args[1]);
    if (!k.ok()) {
      Fail(cmd, k.error().message, c);
      return true;
    }
    c.WizardChooseKeyframe(*k);
  }
  return true;
}

}  // namespace plumbline::app
