// The New project window's, the browser's, the recent projects' and the Locate prompt's parts of
// --dump-state (docs/workstation.md, "State dump"), in their own file so that state_dump.cpp only
// lists them.
#pragma once

#include <nlohmann/json.hpp>

#include "app_state.hpp"

namespace plumbline::app {

// {"open", "model", "images", "map", "use_colmap", "project", "colmap_folder", "creating",
//  "cancelling", "stage", "done", "total", "seconds", "error"}
nlohmann::json NewProjectJson(const AppState& state);
// {"open", "field", "folder", "entries": [{"name", "folder", "pickable"}], "selected", "note",
// "error"}
nlohmann::json BrowserJson(const AppState& state);
// {"file", "projects": [{"path", "exists"}]}
nlohmann::json RecentProjectsJson(const AppState& state);
// null, or {"project", "inputs": [{"input": "model"|"images", "path"}], "relinking", "error"}
nlohmann::json MissingInputsJson(const AppState& state);

}  // namespace plumbline::app
