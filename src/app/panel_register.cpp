// The registration wizard's panel section and overlays (paper section 5.1): the steps with what
// has been clicked, Run, the residuals, Accept; the clicked corners on the model and on the image;
// after a run, the model's edges reprojected onto the keyframe through the new pose.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "glm_eigen.hpp"
#include "image_overlays.hpp"
#include "panels.hpp"

namespace plumbline::app {
namespace {

const ImU32 kCorner = IM_COL32(60, 230, 255, 255);
const ImU32 kPredicted = IM_COL32(255, 60, 200, 255);
const ImU32 kEdge = IM_COL32(255, 240, 60, 200);

void Numbered(ImDrawList* draw, ImVec2 c, int number, ImU32 color) {
  draw->AddCircle(c, 7, color, 16, 2.0f);
  char text[4];
  std::snprintf(text, sizeof(text), "%d", number);
  draw->AddText(ImVec2(c.x + 8, c.y - 18), color, text);
}

std::string KeyframeLabel(const Keyframe& k) {
  return k.image + "  (id " + std::to_string(k.id) + ")";
}

// The place mode's keyframe chooser: only the keyframes the check excluded, each with its reason.
void KeyframeChooser(const WizardState& w, Controller& c) {
  const WizardSession& session = *w.session;
  ImGui::TextWrapped(
      "%zu keyframes disagree with the model. Click in one of them: its group (the excluded "
      "keyframes sharing map points with it) is registered on its own and checked again.",
      session.excluded_keyframes.size());
  std::optional<int> chosen;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##place_keyframe",
                        KeyframeLabel(session.map.keyframes[w.keyframe_index]).c_str())) {
    for (const int k : session.excluded_keyframes) {
      if (ImGui::Selectable(KeyframeLabel(session.map.keyframes[k]).c_str(), k == w.keyframe_index))
        chosen = k;
      if (ImGui::IsItemHovered() && k < static_cast<int>(session.placing.keyframe_checks.size()))
        ImGui::SetTooltip("%s", session.placing.keyframe_checks[k].reason.c_str());
    }
    ImGui::EndCombo();
  }
  if (chosen) c.WizardChooseKeyframe(*chosen);
}

void Steps(AppState& s, Controller& c) {
  WizardState& w = s.wizard;
  const Keyframe& k = w.session->map.keyframes[w.keyframe_index];
  const bool placing = w.session->kind == WizardKind::kPlace;
  ImGui::TextWrapped(placing ? "Placing the excluded keyframes of %s" : "Registering %s",
                     w.session->source.c_str());
  if (placing) KeyframeChooser(w, c);
  ImGui::Text("1. corners on the model: %zu / 4", w.cad_points.size());
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Click four corners of one entity (e.g. a window); each snaps to the nearest vertex");
  for (std::size_t i = 0; i < w.cad_points.size(); ++i)
    ImGui::TextDisabled("   %zu: %.3f %.3f %.3f", i + 1, w.cad_points[i].x(), w.cad_points[i].y(),
                        w.cad_points[i].z());
  ImGui::Text("2. the same corners in keyframe %lld: %zu / 4", static_cast<long long>(k.id),
              w.pixels.size());
  for (std::size_t i = 0; i < w.pixels.size(); ++i)
    ImGui::TextDisabled("   %zu: %.2f, %.2f px", i + 1, w.pixels[i].x(), w.pixels[i].y());
  if (s.shown.index != w.keyframe_index && ImGui::SmallButton("show the keyframe"))
    c.ShowKeyframe(w.keyframe_index);
  if (ImGui::Button("Undo")) c.WizardUndo();
  ImGui::SameLine();
  if (ImGui::Button("Reset")) c.WizardReset();
  ImGui::SameLine();
  ImGui::BeginDisabled(!w.ready());
  if (ImGui::Button(w.running ? (placing ? "Placing ..." : "Registering ...")
                              : (placing ? "3. Place" : "3. Register")))
    c.WizardRun();
  ImGui::EndDisabled();
  if (s.db) {
    // On an open project (again, place) the wizard can be left: nothing is saved.
    ImGui::SameLine();
    ImGui::BeginDisabled(w.saving);
    if (ImGui::Button("Cancel")) c.WizardCancel();
    ImGui::EndDisabled();
  }
  if (w.cad_points.size() == 4 && w.pixels.size() == 4) {
    // The clicks as a file, for `plumbline register PROJECT --clicks FILE`.
    ImGui::SetNextItemWidth(-100);
    ImGui::InputTextWithHint("##clicks", "clicks file (.json)", &w.clicks_path);
    ImGui::SameLine();
    if (ImGui::Button("Save clicks...")) c.WizardSaveClicks(w.clicks_path);
  }
}

// Accept for the place mode: the open project is saved where it is.
void AcceptInPlace(AppState& s, Controller& c) {
  WizardState& w = s.wizard;
  ImGui::BeginDisabled(w.saving);
  if (ImGui::Button(w.saving ? "Saving ..." : "Accept: save the project"))
    c.WizardAccept(s.project_path);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Saves %s and opens it again", s.project_path.c_str());
}

void Result(AppState& s, Controller& c) {
  WizardState& w = s.wizard;
  if (!w.has_result || !w.result) return;
  const WizardResult& r = *w.result;
  if (!r.report.success) {
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1),
                       r.is_placement ? "not placed (the project is unchanged):" : "failed:");
    ImGui::TextWrapped("%s", r.report.message.c_str());
    return;
  }
  if (r.is_placement) {
    ImGui::TextColored(ImVec4(0.5f, 1, 0.5f, 1), "placed %zu keyframes, %d map points moved",
                       r.placed_keyframes.size(), r.points_moved);
  }
  ImGui::Text("%s registration, scale %.5f", r.report.method.c_str(), r.report.cad_from_map.scale);
  ImGui::Text("click residuals (px): %.2f %.2f %.2f %.2f", r.residuals_px[0], r.residuals_px[1],
              r.residuals_px[2], r.residuals_px[3]);
  ImGui::Text("RMS %.2f px; %zu map points, %zu planes", r.rms_px, r.project.point_in_cad.size(),
              r.project.planes.size());
  if (!r.keyframe_counts.empty()) {
    const auto count = [&](const char* state) {
      const auto it = r.keyframe_counts.find(state);
      return it == r.keyframe_counts.end() ? 0 : it->second;
    };
    // Wrapped: these counts are what a placement is judged by, and the panel is narrow.
    ImGui::TextWrapped(
        "keyframes against the model: %d agree, %d undecided, %d excluded, %d relocalised",
        count("agrees"), count("undecided"), count("excluded"), count("relocalised"));
  }
  if (r.report.refine.success)
    ImGui::Text("map to model: median %.1f mm, %d inliers",
                1000 * r.report.refine.median_surface_distance_m, r.report.refine.inliers);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled(
      "Yellow: the model's edges through the new pose. They should lie on the image's edges.");
  ImGui::PopTextWrapPos();
  if (!w.session) return;
  if (w.session->kind == WizardKind::kPlace) return AcceptInPlace(s, c);
  ImGui::SetNextItemWidth(-70);
  ImGui::InputTextWithHint("##out", "project file to save", &w.out_path);
  ImGui::SameLine();
  ImGui::BeginDisabled(w.saving);
  if (ImGui::Button("Accept")) c.WizardAccept(w.out_path);
  ImGui::EndDisabled();
}

}  // namespace

void DrawRegistrationSection(AppState& s, Controller& c) {
  WizardState& w = s.wizard;
  if (w.session && w.session->kind == WizardKind::kPlace) {
    // Placing works on the open project: a site folder has nothing to do with it.
    Steps(s, c);
    return Result(s, c);
  }
  ImGui::SetNextItemWidth(-90);
  const bool enter = ImGui::InputTextWithHint("##site", "site folder (site.json)", &w.site_input,
                                              ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  ImGui::BeginDisabled(w.opening);
  if (ImGui::Button("Open site") || enter) c.OpenSite(w.site_input);
  ImGui::EndDisabled();
  if (s.db && !w.session && ImGui::Button("Register this project again")) c.RegisterOpenProject();
  if (w.session) {
    Steps(s, c);
  } else if (!s.db) {
    ImGui::TextDisabled("Open a site folder to register its map to its model.");
  }
  Result(s, c);
}

void DrawWizardModelMarkers(const AppState& s) {
  if (s.mode != Mode::kRegister || s.wizard.cad_points.empty()) return;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const ScreenRect& v = s.view3d;
  draw->PushClipRect(ImVec2(v.x, v.y), ImVec2(v.x + v.width, v.y + v.height), true);
  for (std::size_t i = 0; i < s.wizard.cad_points.size(); ++i) {
    const Eigen::Vector3d& p = s.wizard.cad_points[i];
    if (const std::optional<glm::dvec2> at = s.camera.ToScreen(Glm(p), v))
      Numbered(draw, ImVec2(static_cast<float>(at->x), static_cast<float>(at->y)),
               static_cast<int>(i + 1), kCorner);
  }
  draw->PopClipRect();
}

void DrawWizardImageOverlay(ImDrawList* draw, const AppState& s, const ScreenFromPixelFn& to_screen,
                            bool with_labels) {
  const WizardState& w = s.wizard;
  const bool result_here = w.has_result && w.result && w.result->report.success &&
                           w.result->keyframe_index == s.shown.index;
  if (result_here) {
    std::vector<ImVec2> line;
    for (const auto& edge : w.result->edges_px) {
      line.clear();
      for (const Eigen::Vector2d& p : edge) line.push_back(to_screen(p));
      draw->AddPolyline(line.data(), static_cast<int>(line.size()), kEdge, ImDrawFlags_None, 1.0f);
    }
  }
  if (s.shown.index != w.keyframe_index) return;
  for (std::size_t i = 0; i < w.pixels.size(); ++i) {
    const ImVec2 at = to_screen(w.pixels[i]);
    if (with_labels) {
      Numbered(draw, at, static_cast<int>(i + 1), kCorner);
    } else {
      draw->AddCircle(at, 5, kCorner, 16, 1.5f);
    }
    if (result_here && w.result->predicted_px[i].allFinite()) {
      const ImVec2 p = to_screen(w.result->predicted_px[i]);
      draw->AddLine(ImVec2(p.x - 5, p.y - 5), ImVec2(p.x + 5, p.y + 5), kPredicted, 1.5f);
      draw->AddLine(ImVec2(p.x - 5, p.y + 5), ImVec2(p.x + 5, p.y - 5), kPredicted, 1.5f);
    }
  }
}

}  // namespace plumbline::app
