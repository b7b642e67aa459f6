// The element browser (issue 14 item 4): every element of the model grouped by storey (the IFC
// text's IfcBuildingStorey containing it, when the model is IFC and the text says so; else one
// group) and then by type, narrowed by a filter (after Inspect all: flagged, measured or not seen
// windows) and by a search that matches any part of a name or GlobalId, case-insensitive. Plain
// data and a pure function, so that tests/app checks them on the CPU; the panel draws the groups
// (panel_elements.cpp), the Controller rebuilds them when the search, filter or inspection change.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "inspection_view.hpp"
#include "plumbline/cad/cad_model.hpp"
#include "plumbline/cad/ifc_text.hpp"

namespace plumbline::app {

// kNotSeen: windows Inspect all could not measure (no view shows them whole, or none matched).
enum class ElementFilter { kAll, kFlagged, kMeasured, kNotSeen };
const char* ElementFilterName(ElementFilter filter);  // "all", "flagged", "measured", "not_seen"
std::optional<ElementFilter> ElementFilterFromName(const std::string& name);

struct ElementGroup {
  std::string storey;         // the storey's name; kNoStorey when the model has none
  std::string type;           // "IfcWindow", ...; "untyped" when the name carries none
  std::vector<int> elements;  // indices into CadModel::elements, in model order
};
inline constexpr const char* kNoStorey = "(no storey)";

// Whether `text` holds `part`, ignoring case (ASCII); an empty part is in every text.
bool ContainsIgnoringCase(const std::string& text, const std::string& part);

// The groups of `cad`'s elements that pass `filter` and `search` (name or GlobalId). Storeys come
// in `storey_order` (lowest first, as the IFC text lists them), then any other, then kNoStorey;
// types alphabetically within a storey. storey_by_guid: GlobalId -> storey name (empty: one
// group). colouring: the last Inspect all (null: the inspection filters pass nothing).
std::vector<ElementGroup> GroupElements(const CadModel& cad,
                                        const std::map<std::string, std::string>& storey_by_guid,
                                        const std::vector<std::string>& storey_order,
                                        const InspectionColouring* colouring, ElementFilter filter,
                                        const std::string& search);

// The storeys of an IFC file's products, as GroupElements takes them: GlobalId -> the containing
// IfcBuildingStorey's name (products in none are left out), and the storeys lowest first.
struct ElementStoreys {
  std::map<std::string, std::string> by_guid;
  std::vector<std::string> order;
};
ElementStoreys StoreysOf(const IfcTextFacts& facts);

// The element browser's part of the AppState.
struct ElementBrowser {
  std::string search;
  ElementFilter filter = ElementFilter::kAll;
  std::map<std::string, std::string> storey_by_guid;  // from the IFC text; empty: none
  std::vector<std::string> storey_order;
  bool loading_storeys = false;
  std::string storeys_note;          // where the storeys come from, or why there are none
  std::vector<ElementGroup> groups;  // GroupElements of the above, rebuilt by the Controller
  std::size_t shown = 0;             // elements in `groups`
};

}  // namespace plumbline::app
