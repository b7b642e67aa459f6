// The script's project and file commands (script_commands.hpp): File > Open, the recent projects,
// File > New project, the folder browser and Locate...; each calls the Controller action the
// window's widget calls.
#include "file_browser.hpp"
#include "script_context.hpp"

namespace plumbline::app {
namespace {

// The open browser lists `name`; otherwise false, and the banner says why.
bool BrowserLists(const ScriptCommand& command, const std::string& name, ScriptContext& context) {
  const FileBrowser& b = context.state.dialogs.browser;
  if (!b.open) {
    context.Fail(command, "no browser is open");
    return false;
  }
  bool listed = false;
  for (const BrowserEntry& e : b.entries) listed = listed || e.name == name;
  if (!listed) context.Fail(command, "'" + name + "' is not listed in " + b.folder);
  return listed;
}

}  // namespace

void RunOpen(const ScriptCommand& command, ScriptContext& context) {
  context.controller.SetOpenPathInput(command.args[0]);
  context.controller.OpenFile(command.args[0]);  // a project, or a BCF (as the Open button)
}

void RunOpenRecent(const ScriptCommand& command, ScriptContext& context) {
  const std::size_t i = static_cast<std::size_t>(command.numbers[0]);
  const std::size_t count = context.state.dialogs.recent.size();
  if (i >= count)
    return context.Fail(command, "there are " + std::to_string(count) + " recent projects");
  context.controller.OpenRecent(i);
}

void RunFileNew(const ScriptCommand&, ScriptContext& context) {
  context.controller.ShowNewProject();
}

void RunNewProject(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<std::string>& a = command.args;
  NewProjectForm form;
  form.model = a[0];
  form.images = a[1];
  form.use_colmap = a[2] == "colmap";
  form.map = form.use_colmap ? std::string() : a[2];
  form.project = a[3];
  context.controller.ShowNewProject();
  context.controller.SetNewProjectForm(std::move(form));
  context.controller.CreateProject();
}

void RunNewProjectCancel(const ScriptCommand& command, ScriptContext& context) {
  if (!context.state.dialogs.new_project.creating)
    return context.Fail(command, "no new project is being created");
  context.controller.CancelCreateProject();
}

void RunBrowse(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<std::string>& a = command.args;
  context.controller.Browse(*BrowseFieldFromName(a[0]), a.size() > 1 ? a[1] : std::string());
}

void RunBrowseClick(const ScriptCommand& command, ScriptContext& context) {
  if (BrowserLists(command, command.args[0], context))
    context.controller.BrowserClick(command.args[0]);
}

void RunBrowseDouble(const ScriptCommand& command, ScriptContext& context) {
  if (BrowserLists(command, command.args[0], context))
    context.controller.BrowserDoubleClick(command.args[0]);
}

void RunBrowseChoose(const ScriptCommand& command, ScriptContext& context) {
  if (!context.state.dialogs.browser.open) return context.Fail(command, "no browser is open");
  context.controller.BrowserChoose();
}

void RunRelink(const ScriptCommand& command, ScriptContext& context) {
  context.controller.Relink(command.args[0], command.args[1]);
}

}  // namespace plumbline::app
