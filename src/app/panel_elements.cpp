// The element browser (issue 14 item 4; element_browser.hpp): a search box matching any part of a
// name or GlobalId as it is typed, the filter buttons, and every element grouped by storey and
// type; a click on one selects it as a click on the model does.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <optional>
#include <string>

#include "panels.hpp"

namespace plumbline::app {
namespace {

ImU32 Color(const Rgb& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1)); }

void FilterButtons(const AppState& s, Controller& c) {
  int filter = static_cast<int>(s.elements.filter);
  ImGui::RadioButton("all", &filter, static_cast<int>(ElementFilter::kAll));
  // The inspection's filters mean something once Inspect all has run.
  ImGui::BeginDisabled(!s.inspect.report);
  ImGui::SameLine();
  ImGui::RadioButton("flagged", &filter, static_cast<int>(ElementFilter::kFlagged));
  ImGui::SameLine();
  ImGui::RadioButton("measured", &filter, static_cast<int>(ElementFilter::kMeasured));
  ImGui::SameLine();
  ImGui::RadioButton("not seen", &filter, static_cast<int>(ElementFilter::kNotSeen));
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Windows Inspect all could not measure (not seen whole, or no match)");
  if (filter != static_cast<int>(s.elements.filter))
    c.SetElementFilter(static_cast<ElementFilter>(filter));
}

// One element's row: its deviation colour (after Inspect all) and its name.
bool ElementRow(const AppState& s, int element) {
  const CadElement& e = s.db->cad().elements[element];
  if (const WindowColour* k = s.inspect.report && s.layers.deviation
                                  ? FindWindowColour(s.inspect.colouring, element)
                                  : nullptr) {
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float h = ImGui::GetTextLineHeight();
    ImGui::GetWindowDrawList()->AddRectFilled(at, ImVec2(at.x + 0.6f * h, at.y + h), Color(k->rgb));
  }
  ImGui::Indent(ImGui::GetTextLineHeight());
  ImGui::PushID(element);
  const bool chosen =
      ImGui::Selectable(e.name.c_str(), s.has_selection && s.selection.element == element);
  ImGui::PopID();
  ImGui::Unindent(ImGui::GetTextLineHeight());
  if (ImGui::IsItemHovered() && !e.guid.empty()) ImGui::SetTooltip("GlobalId %s", e.guid.c_str());
  return chosen;
}

// The groups as a tree: storeys, then types; open while narrowed or filtering, so that what
// passes shows.
std::optional<int> GroupTree(const AppState& s) {
  const std::vector<ElementGroup>& groups = s.elements.groups;
  const bool narrowed = !s.elements.search.empty() || s.elements.filter != ElementFilter::kAll;
  std::optional<int> chosen;
  for (std::size_t g = 0; g < groups.size();) {
    const std::string& storey = groups[g].storey;
    std::size_t end = g;
    while (end < groups.size() && groups[end].storey == storey) ++end;
    if (narrowed) ImGui::SetNextItemOpen(true);
    const bool storey_open = ImGui::TreeNodeEx(storey.c_str(), ImGuiTreeNodeFlags_DefaultOpen);
    for (; g < end; ++g) {
      if (!storey_open) continue;
      const ElementGroup& group = groups[g];
      const std::string label =
          group.type + " (" + std::to_string(group.elements.size()) + ")##" + storey + group.type;
      if (narrowed) ImGui::SetNextItemOpen(true);
      if (!ImGui::TreeNode(label.c_str())) continue;
      for (int e : group.elements)
        if (ElementRow(s, e)) chosen = e;
      ImGui::TreePop();
    }
    if (storey_open) ImGui::TreePop();
  }
  return chosen;
}

}  // namespace

void DrawElementBrowser(AppState& s, Controller& c) {
  if (!s.db) {
    ImGui::TextDisabled("Open a registered project.");
    return;
  }
  std::string search = s.elements.search;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputTextWithHint("##element browser search", "part of a name or GlobalId", &search))
    c.SetElementSearch(search);
  FilterButtons(s, c);
  ImGui::TextDisabled(
      "%zu of %zu elements; %s", s.elements.shown, s.db->cad().elements.size(),
      s.elements.loading_storeys ? "reading storeys ..." : s.elements.storeys_note.c_str());
  ImGui::BeginChild("##element tree", ImVec2(0, 220), true);
  const std::optional<int> chosen = GroupTree(s);
  ImGui::EndChild();
  if (chosen) c.ChooseElement(*chosen);
}

}  // namespace plumbline::app
