#include <cstdio>
#include <optional>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "panels.hpp"

namespace plumbline::app {

int FixedPanelFlags() {
  return ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
         ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
}

namespace {

void FileMenu(AppState& s, Controller& c) {
  if (!ImGui::BeginMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New project...")) c.ShowNewProject();
    // A project, or BCF read back (a .bcfzip or a BCF folder); also by a drop on the window.
    if (ImGui::MenuItem("Open...")) c.Browse(BrowseField::kOpen, s.project_path);
    if (ImGui::BeginMenu("Open recent", !s.dialogs.recent.empty())) {
      std::optional<std::size_t> open;
      for (std::size_t i = 0; i < s.dialogs.recent.size(); ++i) {
        const RecentProject& r = s.dialogs.recent[i];
        const std::string label =
            r.path + (r.exists ? "" : " (missing)") + "##" + std::to_string(i);
        if (ImGui::MenuItem(label.c_str(), nullptr, false, r.exists)) open = i;
      }
      ImGui::EndMenu();
      if (open) c.OpenRecent(*open);
    }
    if (ImGui::MenuItem("Save", "Ctrl+S", false, s.db && !s.saving)) c.Save();
    ImGui::EndMenu();
  }
  ImGui::EndMenuBar();
}

void ProjectSection(AppState& s, Controller& c) {
  ImGui::TextWrapped("%s", s.project_path.empty() ? "(no project)" : s.project_path.c_str());
  // The keyframe check against the model: what queries, inspection and texturing leave out.
  if (s.db && !s.db->project().keyframe_checks.empty()) {
    int agrees = 0, undecided = 0, excluded = 0, relocalised = 0;
    for (const KeyframeCheck& k : s.db->project().keyframe_checks)
      (k.state == "agrees"        ? agrees
       : k.state == "excluded"    ? excluded
       : k.state == "relocalised" ? relocalised
                                  : undecided)++;
    ImGui::TextWrapped("keyframes: %d agree with the model, %d undecided", agrees, undecided);
    if (excluded || relocalised) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.6f, 0.3f, 1.0f));
      ImGui::TextWrapped("%d excluded, %d relocalised (pose disagreed)", excluded, relocalised);
      ImGui::PopStyleColor();
      if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        int shown = 0;
        const auto& checks = s.db->project().keyframe_checks;
        for (std::size_t i = 0; i < checks.size() && shown < 8; ++i)
          if (checks[i].state == "excluded" || checks[i].state == "relocalised")
            ImGui::Text("%s: %s", s.db->project().map.keyframes[i].image.c_str(),
                        checks[i].reason.c_str()),
                ++shown;
        ImGui::EndTooltip();
      }
      // Excluded keyframes are in no ranked view; clicks of their own can place them (issue 12).
      const bool placing = s.wizard.session && s.wizard.session->kind == WizardKind::kPlace;
      if (excluded && !placing) {
        ImGui::BeginDisabled(s.wizard.saving || s.saving);
        if (ImGui::Button("Place excluded keyframes...")) c.PlaceExcludedKeyframes();
        ImGui::EndDisabled();
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip(
              "Four corners on the model and the same four in an excluded keyframe register its "
              "group on its own");
      }
    }
  }
  ImGui::SetNextItemWidth(-60);
  const bool enter =
      ImGui::InputTextWithHint("##open", "project (.plumbline) or BCF (.bcfzip)",
                               &s.open_path_input, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("Open") || enter) c.OpenFile(s.open_path_input);
  if (ImGui::Button("New project...")) c.ShowNewProject();
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.db || s.saving);
  const std::string save =
      s.measurements_unsaved || s.region.unsaved() ? "Save *  (Ctrl+S)" : "Save  (Ctrl+S)";
  if (ImGui::Button(save.c_str())) c.Save();
  ImGui::EndDisabled();
}

void ModeAndLayers(AppState& s, Controller& c) {
  int mode = static_cast<int>(s.mode);
  ImGui::RadioButton("Inspect", &mode, static_cast<int>(Mode::kInspect));
  ImGui::SameLine();
  ImGui::RadioButton("Measure (M)", &mode, static_cast<int>(Mode::kMeasure));
  ImGui::SameLine();
  ImGui::RadioButton("Register", &mode, static_cast<int>(Mode::kRegister));
  if (mode != static_cast<int>(s.mode)) {
    s.mode = static_cast<Mode>(mode);
    c.CancelPendingMeasurement();
  }
  ImGui::Checkbox("map points", &s.layers.points);
  ImGui::SameLine();
  ImGui::Checkbox("frustums", &s.layers.frustums);
  ImGui::SameLine();
  ImGui::Checkbox("edges", &s.layers.edges);
  ImGui::Checkbox("outline", &s.layers.outline);
  ImGui::SameLine();
  bool windows = s.layers.windows;
  if (ImGui::Checkbox("windows", &windows)) c.SetWindowsOverlay(windows);
  ImGui::SameLine();
  ImGui::Checkbox("corner snap", &s.layers.corner_snap);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Snap measurement clicks to a corner within a few pixels: a detected "
        "window's corner first (turn on 'windows'), else cv::cornerSubPix");
  if (ImGui::Button("Fit view (F)")) c.FitView();
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.has_selection);
  if (ImGui::Button("Focus selection")) c.FocusOnElement(s.selection.element_name);
  ImGui::EndDisabled();
}

void SearchAndSelection(AppState& s, Controller& c) {
  ImGui::SetNextItemWidth(-60);
  const bool enter =
      ImGui::InputTextWithHint("##search", "element name or GlobalId", &s.search_input,
                               ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("Find") || enter) c.QueryByName(s.search_input);
  if (!s.has_selection) {
    ImGui::TextDisabled("Click an element on the model.");
    return;
  }
  const QueryResult& q = s.selection;
  ImGui::TextWrapped("%s", q.element_name.c_str());
  ImGui::Text("type %s", q.element_type.empty() ? "-" : q.element_type.c_str());
  if (!q.element_guid.empty()) ImGui::Text("GlobalId %s", q.element_guid.c_str());
  ImGui::Text("vertex %.3f %.3f %.3f m", q.snapped_vertex.x(), q.snapped_vertex.y(),
              q.snapped_vertex.z());
  ImGui::Text("source keyframe %lld, %zu ranked views", static_cast<long long>(q.source_keyframe),
              q.views.size());
  DrawSelectedWindowFigures(s);
}

void MeasurementList(AppState& s, Controller& c) {
  if (s.measurements.empty()) {
    ImGui::TextDisabled("Measure mode: two clicks on the image.");
    return;
  }
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("measurements", 5, flags, ImVec2(0, ImGui::GetContentRegionAvail().y)))
    return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("kf");
  ImGui::TableSetupColumn("distance");
  ImGui::TableSetupColumn("method");
  ImGui::TableSetupColumn("element", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("");
  ImGui::TableHeadersRow();
  std::optional<std::size_t> to_delete;
  for (std::size_t i = 0; i < s.measurements.size(); ++i) {
    const ProjectMeasurement& m = s.measurements[i];
    ImGui::PushID(static_cast<int>(i));
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    // Selecting the row shows the keyframe the measurement was taken on.
    if (ImGui::Selectable(
            std::to_string(m.keyframe_id).c_str(), false,
            ImGuiSelectableFlags_SpanAllColumns | ImGuiSelectableFlags_AllowItemOverlap))
      c.ShowKeyframe(s.KeyframeIndex(m.keyframe_id));
    ImGui::TableNextColumn();
    ImGui::Text("%.3f m +- %.1f mm", m.distance_m, 1000 * m.sigma_m);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(m.method.c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(m.element.empty() ? "-" : m.element.c_str());
    if (ImGui::IsItemHovered() && !m.element.empty()) ImGui::SetTooltip("%s", m.element.c_str());
    ImGui::TableNextColumn();
    if (ImGui::SmallButton("x")) to_delete = i;
    ImGui::PopID();
  }
  ImGui::EndTable();
  if (to_delete) c.DeleteMeasurement(*to_delete);
}

}  // namespace

void DrawLeftPanel(AppState& s, Controller& c, const Layout& layout) {
  ImGui::SetNextWindowPos(ImVec2(layout.left.x, layout.left.y));
  ImGui::SetNextWindowSize(ImVec2(layout.left.width, layout.left.height));
  ImGui::Begin("plumbline", nullptr, FixedPanelFlags() | ImGuiWindowFlags_MenuBar);
  FileMenu(s, c);
  if (ImGui::CollapsingHeader("Project", ImGuiTreeNodeFlags_DefaultOpen)) ProjectSection(s, c);
  // Open when the project has several flights.
  if (s.flights.flights.size() > 1) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::CollapsingHeader("Flights")) DrawFlightsSection(s, c);
  if (ImGui::CollapsingHeader("Mode and layers", ImGuiTreeNodeFlags_DefaultOpen))
    ModeAndLayers(s, c);
  // Open while registering: the steps are the mode's instructions.
  if (s.mode == Mode::kRegister) ImGui::SetNextItemOpen(true);
  if (ImGui::CollapsingHeader("Registration")) DrawRegistrationSection(s, c);
  if (ImGui::CollapsingHeader("Element", ImGuiTreeNodeFlags_DefaultOpen)) SearchAndSelection(s, c);
  if (ImGui::CollapsingHeader("Inspection", ImGuiTreeNodeFlags_DefaultOpen))
    DrawInspectSection(s, c);
  // Open once a BCF is read, so that its topics show.
  if (s.bcf.archive || s.bcf.opening) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::CollapsingHeader("BCF topics")) DrawBcfSection(s, c);
  if (ImGui::CollapsingHeader("Element browser", ImGuiTreeNodeFlags_DefaultOpen))
    DrawElementBrowser(s, c);
  if (ImGui::CollapsingHeader("Region and fly-through", ImGuiTreeNodeFlags_DefaultOpen))
    DrawRegionSection(s, c);
  char title[64];
  std::snprintf(title, sizeof(title), "Measurements (%zu)###measurements", s.measurements.size());
  if (ImGui::CollapsingHeader(title, ImGuiTreeNodeFlags_DefaultOpen)) MeasurementList(s, c);
  ImGui::End();
}

}  // namespace plumbline::app
