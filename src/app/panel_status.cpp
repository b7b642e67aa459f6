#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <imgui.h>
#include <imgui_internal.h>  // BringWindowToDisplayFront

#include "panels.hpp"

namespace plumbline::app {

void DrawStatusBar(const AppState& s, const Controller& c, const Layout& layout) {
  ImGui::SetNextWindowPos(ImVec2(layout.status.x, layout.status.y));
  ImGui::SetNextWindowSize(ImVec2(layout.status.width, layout.status.height));
  ImGui::Begin("##status", nullptr,
               FixedPanelFlags() | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  const std::vector<std::string> busy = c.BusyLabels();
  if (!busy.empty()) {
    // The core's loaders report no fractions: a bar that sweeps says "working", not "how far".
    const float sweep = static_cast<float>(std::fmod(ImGui::GetTime(), 1.0));
    ImGui::ProgressBar(sweep, ImVec2(90, 0), "working");
    ImGui::SameLine();
    std::string all;
    for (const std::string& b : busy) all += (all.empty() ? "" : " | ") + b;
    ImGui::TextUnformatted(all.c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("|");
    ImGui::SameLine();
  }
  DrawProjectStatus(s);
  DrawRegionStatus(s);
  DrawInspectStatus(s);
  char right[128];
  std::snprintf(right, sizeof(right), "%s%s  %.1f ms/frame",
                s.measurements_unsaved || s.region.unsaved() ? "unsaved  " : "", ModeName(s.mode),
                1000.0f / std::max(ImGui::GetIO().Framerate, 1e-3f));
  const float w = ImGui::CalcTextSize(right).x;
  // A long status (paths) is cut before the mode and frame time, not drawn over them.
  const ImVec2 at = ImGui::GetCursorScreenPos();
  ImGui::PushClipRect(
      at, ImVec2(layout.status.x + layout.status.width - w - 24, at.y + layout.status.height),
      true);
  ImGui::TextUnformatted(s.status.c_str());
  ImGui::PopClipRect();
  ImGui::SameLine(std::max(layout.status.width - w - 12, ImGui::GetCursorPosX() + 20));
  ImGui::TextUnformatted(right);
  ImGui::End();
}

void DrawErrorBanner(AppState& s, const Layout& layout) {
  if (s.errors.size() <= s.errors_dismissed) return;
  const ScreenRect& v = layout.view3d;
  ImGui::SetNextWindowPos(ImVec2(v.x + 10, v.y + 10));
  ImGui::SetNextWindowSize(ImVec2(std::max(v.width - 20, 100.0f), 0));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.55f, 0.08f, 0.08f, 0.95f));
  ImGui::Begin("Error", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysAutoResize);
  // Over the New project window and the Locate prompt, whichever was clicked last.
  ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
  // The latest few; the rest are in --dump-state and were on the status bar.
  const std::size_t first =
      std::max(s.errors_dismissed, s.errors.size() - std::min<std::size_t>(s.errors.size(), 4));
  for (std::size_t i = first; i < s.errors.size(); ++i)
    ImGui::TextWrapped("%s", s.errors[i].c_str());
  if (ImGui::Button("Dismiss")) s.errors_dismissed = s.errors.size();
  ImGui::End();
  ImGui::PopStyleColor();
}

}  // namespace plumbline::app
