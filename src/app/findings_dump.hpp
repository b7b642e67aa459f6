// The findings' parts of --dump-state (issue 14; docs/workstation.md, "Scripts"): Inspect all and
// the colours it gave the windows, the exports, a BCF read back, the element browser.
#pragma once

#include <nlohmann/json.hpp>

#include "app_state.hpp"

namespace plumbline::app {

// {"running", "done", "total", "seconds", "tolerance_m", "bcf_every_measured", "has_report",
//  "windows", "measured", "flagged", "legend": {"within", "over", "not_measured", "tolerance_m",
//  "max_deviation_m", "shown"}, "colours": [{"element", "name", "guid", "class", "deviation_m",
//  "rgb"}], "selected": figures of the selected window or null, "exporting", "export_folder",
//  "export_message", "bcf_written"}
nlohmann::json InspectionJson(const AppState& state);
// {"path", "opening", "version", "topics": [{"guid", "title", "selection", "camera": {"viewpoint",
//  "direction", "up", "field_of_view_deg"} or null}], "chosen", "message", "selected_guid"}
nlohmann::json BcfJson(const AppState& state);
// {"search", "filter", "shown", "storeys_note", "groups": [{"storey", "type", "elements":
// [names]}]}
nlohmann::json ElementBrowserJson(const AppState& state);

}  // namespace plumbline::app
