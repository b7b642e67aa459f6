// The Inspection section of the left panel (issue 14 item 4): the tolerance, Inspect all with its
// progress, the colour legend, Export BCF and Report; the figures of a selected window; the
// legend over the 3D view; the progress bars in the status bar.
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "panels.hpp"

namespace plumbline::app {
namespace {

const ImVec4 kNote(1.0f, 0.85f, 0.45f, 1.0f);

ImU32 Color(const Rgb& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1)); }

// A bar from `from` to `to`, `width` wide, at the cursor.
void GradientBar(const Rgb& from, const Rgb& to, float width) {
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float h = ImGui::GetTextLineHeight();
  ImGui::GetWindowDrawList()->AddRectFilledMultiColor(
      at, ImVec2(at.x + width, at.y + h), Color(from), Color(to), Color(to), Color(from));
  ImGui::Dummy(ImVec2(width, h));
}

void Swatch(const Rgb& c) { GradientBar(c, c, ImGui::GetTextLineHeight()); }

// The scale and the three classes with their counts.
void Legend(const InspectionColouring& k) {
  const float bar = 70;
  GradientBar(kWithinZeroRgb, kWithinEdgeRgb, bar);
  ImGui::SameLine();
  ImGui::Text("within %.1f cm: %d", 100 * k.tolerance_m, k.within);
  GradientBar(kOverEdgeRgb, kOverFarRgb, bar);
  ImGui::SameLine();
  ImGui::Text("over (to %.0fx and beyond): %d", kOverFarTolerances, k.over);
  Swatch(kNotMeasuredRgb);
  ImGui::SameLine();
  ImGui::Text("not measured: %d", k.not_measured);
}

void ProgressLine(int done, int total, const char* what) {
  char overlay[64];
  std::snprintf(overlay, sizeof(overlay), "%s %d/%d", what, done, total);
  ImGui::ProgressBar(total > 0 ? static_cast<float>(done) / total : 0.0f, ImVec2(-1, 0), overlay);
}

void InspectControls(AppState& s, Controller& c) {
  InspectAllState& in = s.inspect;
  float tolerance_cm = static_cast<float>(100 * in.tolerance_m);
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputFloat("tolerance cm", &tolerance_cm, 0.5f, 1.0f, "%.1f"))
    c.SetInspectOptions(std::clamp(static_cast<double>(tolerance_cm), 0.0, 100.0) / 100.0,
                        in.bcf_every_measured);
  ImGui::SameLine();
  ImGui::BeginDisabled(in.running);
  if (ImGui::Button(in.running ? "Inspecting ..." : "Inspect all")) c.InspectAll();
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Every window measured in its best views, off the UI thread");
  if (in.running) ProgressLine(in.done, in.total, "windows");
}

void ExportControls(AppState& s, Controller& c) {
  InspectAllState& in = s.inspect;
  ImGui::BeginDisabled(!in.report || in.exporting);
  if (ImGui::Button("Export BCF")) c.ExportBcf();
  ImGui::SameLine();
  if (ImGui::Button("Report")) c.ExportReport();
  ImGui::EndDisabled();
  ImGui::SameLine();
  bool every = in.bcf_every_measured;
  if (ImGui::Checkbox("BCF: all measured", &every)) c.SetInspectOptions(in.tolerance_m, every);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A topic for every measured window, within tolerance too (not only flagged)");
  if (in.exporting) ProgressLine(in.export_done, in.export_total, "snapshots");
  if (!in.export_message.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kNote);
    ImGui::TextWrapped("%s", in.export_message.c_str());
    ImGui::PopStyleColor();
  }
}

}  // namespace

void DrawInspectSection(AppState& s, Controller& c) {
  if (!s.db) {
    ImGui::TextDisabled("Open a registered project.");
    return;
  }
  InspectControls(s, c);
  const InspectAllState& in = s.inspect;
  if (!in.report) {
    if (!in.running) ImGui::TextDisabled("Inspect all, then the windows show their deviation.");
    return;
  }
  bool colour = s.layers.deviation;
  if (ImGui::Checkbox("colour windows by deviation", &colour))
    c.SetLayer(&Layers::deviation, colour);
  Legend(in.colouring);
  ExportControls(s, c);
}

void DrawSelectedWindowFigures(const AppState& s) {
  if (!s.has_selection || !s.inspect.report) return;
  const WindowColour* k = FindWindowColour(s.inspect.colouring, s.selection.element);
  if (!k) return;
  ImGui::Separator();
  Swatch(k->rgb);
  ImGui::SameLine();
  ImGui::TextUnformatted("Inspect all:");
  for (const std::string& line : WindowFigures(s.inspect.report->windows[k->window]))
    ImGui::TextWrapped("%s", line.c_str());
}

void DrawInspectionLegend(const AppState& s, const Layout& layout) {
  if (!s.db || !s.inspect.report || !s.layers.deviation || s.fly.active) return;
  const ScreenRect& v = layout.view3d;
  ImGui::SetNextWindowPos(ImVec2(v.x + 10, v.y + v.height - 10), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowBgAlpha(0.75f);
  ImGui::Begin("##deviation legend", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  ImGui::Text("Window deviation (max of width, height)");
  Legend(s.inspect.colouring);
  ImGui::End();
}

void DrawInspectStatus(const AppState& s) {
  const InspectAllState& in = s.inspect;
  if (!in.running && !in.exporting) return;
  char overlay[64];
  const int done = in.running ? in.done : in.export_done;
  const int total = in.running ? in.total : in.export_total;
  std::snprintf(overlay, sizeof(overlay), "%s %d/%d", in.running ? "windows" : "snapshots", done,
                total);
  ImGui::ProgressBar(total > 0 ? static_cast<float>(done) / total : 0.0f, ImVec2(160, 0), overlay);
  ImGui::SameLine();
  if (in.running) {
    ImGui::Text("inspecting %.1f s", in.seconds);
  } else {
    ImGui::Text("writing the %s", in.exporting_what.c_str());
  }
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
}

}  // namespace plumbline::app
