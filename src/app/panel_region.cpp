// The Region section of the left panel (paper Figure 2a, section 5.6; issue 7 items 4-5): the
// inspection region's elements, Clear region, the texturing options and Texture region, the
// fly-through switch; and the texturing progress and fly speed in the status bar.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "panels.hpp"

namespace plumbline::app {
namespace {

void RegionList(AppState& s, Controller& c) {
  if (s.region.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("No region: texturing takes every facade plane.");
    ImGui::PopStyleColor();
    return;
  }
  const float rows = static_cast<float>(std::min<std::size_t>(s.region.size(), 5));
  ImGui::BeginChild("##region", ImVec2(0, rows * ImGui::GetFrameHeightWithSpacing() + 4), true);
  std::optional<int> to_remove;
  for (int e : s.region.elements()) {
    ImGui::PushID(e);
    if (ImGui::SmallButton("x")) to_remove = e;
    ImGui::SameLine();
    const std::string& name = s.db->cad().elements[e].name;
    ImGui::TextUnformatted(name.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", name.c_str());
    ImGui::PopID();
  }
  ImGui::EndChild();
  if (to_remove) c.ToggleRegionElement(*to_remove);
}

void TexturingControls(AppState& s, Controller& c) {
  Texturing& t = s.texturing;
  float texel_cm = static_cast<float>(100 * t.texel_size_m);
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputFloat("texel cm", &texel_cm, 0.5f, 1.0f, "%.1f"))
    t.texel_size_m = std::clamp(static_cast<double>(texel_cm), 0.1, 100.0) / 100.0;
  ImGui::SameLine();
  int method = t.paper_method ? 1 : 0;
  ImGui::RadioButton("ortho", &method, 0);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Each texel from its best view, occlusion-aware, seams blended (default)");
  ImGui::SameLine();
  ImGui::RadioButton("paper", &method, 1);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "The paper's: every 10th keyframe stitched (cv::Stitcher), mapped to the plane");
  t.paper_method = method == 1;

  ImGui::BeginDisabled(!s.db || t.running);
  if (ImGui::Button(t.running ? "Texturing ..." : "Texture region")) c.StartTexturing();
  ImGui::EndDisabled();
  if (t.running) {
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) c.CancelTexturing();
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!t.has_model);
  if (ImGui::Button(s.fly.active ? "Back to inspection (T)" : "Fly through (T)"))
    c.ToggleFlyThrough();
  ImGui::EndDisabled();
  if (t.has_model) {
    ImGui::TextWrapped("%s: %s", t.region_size ? "region" : "all facades", t.summary.c_str());
  } else if (!t.running) {
    ImGui::TextDisabled("Texture the region, then fly through it (T).");
  }
}

}  // namespace

void DrawRegionSection(AppState& s, Controller& c) {
  if (!s.db) {
    ImGui::TextDisabled("Open a registered project.");
    return;
  }
  ImGui::Text("%zu element%s%s", s.region.size(), s.region.size() == 1 ? "" : "s",
              s.region.unsaved() ? "  (unsaved)" : "");
  ImGui::SameLine();
  ImGui::BeginDisabled(s.region.empty());
  if (ImGui::SmallButton("Clear region")) c.ClearRegion();
  ImGui::EndDisabled();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextWrapped(
      "Shift+click: element in/out; Shift+drag: add a box; Ctrl+Shift+drag: remove.");
  ImGui::PopStyleColor();
  RegionList(s, c);
  TexturingControls(s, c);
}

void DrawRegionStatus(const AppState& s) {
  const Texturing& t = s.texturing;
  if (t.running) {
    // A real fraction from TextureOptions::progress: how far the current stage is.
    char overlay[64];
    std::snprintf(overlay, sizeof(overlay), "%s %d/%d", t.stage.c_str(), t.done, t.total);
    const float fraction = t.total > 0 ? static_cast<float>(t.done) / t.total : 0.0f;
    ImGui::ProgressBar(fraction, ImVec2(160, 0), overlay);
    ImGui::SameLine();
    ImGui::Text("texturing %.1f s", t.seconds);
    ImGui::SameLine();
    ImGui::TextDisabled("|");
    ImGui::SameLine();
  }
  if (s.fly.active) {
    ImGui::Text("FLY %.2f m/s", s.fly.speed_m_per_s);
    ImGui::SameLine();
    ImGui::TextDisabled("WASD, Q/E, drag look, wheel/+- speed, T/Esc back |");
    ImGui::SameLine();
  }
}

}  // namespace plumbline::app
