#include "project_dialogs_dump.hpp"

namespace plumbline::app {

using nlohmann::json;

json NewProjectJson(const AppState& s) {
  const NewProjectDialog& n = s.dialogs.new_project;
  const NewProjectForm& f = n.form;
  return {
      {"open", n.open},
      {"model", f.model},
      {"images", f.images},
      {"map", f.map},
      {"use_colmap", f.use_colmap},
      {"project", f.project},
      {"colmap_folder", f.project.empty() ? std::string() : ColmapFolderFor(f.project).string()},
      {"creating", n.creating},
      {"cancelling", n.cancelling},
      {"stage", n.stage},
      {"done", n.done},
      {"total", n.total},
      {"seconds", n.seconds},
      {"error", n.error}};
}

json BrowserJson(const AppState& s) {
  const FileBrowser& b = s.dialogs.browser;
  json entries = json::array();
  for (const BrowserEntry& e : b.entries)
    entries.push_back({{"name", e.name}, {"folder", e.folder}, {"pickable", e.pickable}});
  return {{"open", b.open},         {"field", BrowseFieldName(b.field)},
          {"folder", b.folder},     {"entries", entries},
          {"selected", b.selected}, {"note", b.note},
          {"error", b.error}};
}

json RecentProjectsJson(const AppState& s) {
  json projects = json::array();
  for (const RecentProject& r : s.dialogs.recent)
    projects.push_back({{"path", r.path}, {"exists", r.exists}});
  return {{"file", s.dialogs.recent_file}, {"projects", projects}};
}

json MissingInputsJson(const AppState& s) {
  const LocatePrompt& l = s.dialogs.locate;
  if (!l.open) return nullptr;
  json inputs = json::array();
  for (const MissingInput& m : l.missing) inputs.push_back({{"input", m.input}, {"path", m.path}});
  return {
      {"project", l.project}, {"inputs", inputs}, {"relinking", l.relinking}, {"error", l.error}};
}

}  // namespace plumbline::app
