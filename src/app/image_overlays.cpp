#include "image_overlays.hpp"

#include <cstdio>

#include "model_mesh.hpp"
#include "outline.hpp"

namespace plumbline::app {
namespace {

const ImU32 kOutline = IM_COL32(kHighlightRgb[0], kHighlightRgb[1], kHighlightRgb[2], 255);
const ImU32 kWindow = IM_COL32(0, 220, 255, 230);
const ImU32 kMeasurement = IM_COL32(255, 40, 90, 255);
const ImU32 kPending = IM_COL32(255, 230, 0, 255);

void Outline(ImDrawList* draw, const AppState& s, const ScreenFromPixelFn& to_screen) {
  if (!s.layers.outline || !s.has_selection || !s.db) return;
  const int k = s.shown.index;
  const std::vector<Eigen::Vector2d> outline = ProjectFaceOutline(
      s.db->CameraOf(k), s.db->project().keyframe_cam_from_cad[k], s.selection.face);
  std::vector<ImVec2> points;
  points.reserve(outline.size());
  for (const Eigen::Vector2d& p : outline) points.push_back(to_screen(p));
  if (points.size() > 2)
    draw->AddPolyline(points.data(), static_cast<int>(points.size()), kOutline, ImDrawFlags_Closed,
                      2.0f);
}

void Windows(ImDrawList* draw, const AppState& s, const ScreenFromPixelFn& to_screen) {
  if (!s.layers.windows) return;
  for (const DetectedWindow& w : s.shown.windows) {
    ImVec2 quad[4];
    for (int i = 0; i < 4; ++i) quad[i] = to_screen(w.corners[i]);
    draw->AddPolyline(quad, 4, kWindow, ImDrawFlags_Closed, 1.5f);
  }
}

void Cross(ImDrawList* draw, ImVec2 c, float r, ImU32 color) {
  draw->AddLine(ImVec2(c.x - r, c.y), ImVec2(c.x + r, c.y), color, 1.5f);
  draw->AddLine(ImVec2(c.x, c.y - r), ImVec2(c.x, c.y + r), color, 1.5f);
}

void Measurements(ImDrawList* draw, const AppState& s, const ScreenFromPixelFn& to_screen,
                  bool with_labels) {
  const std::int64_t shown_id = s.db->project().map.keyframes[s.shown.index].id;
  for (const ProjectMeasurement& m : s.measurements) {
    if (m.keyframe_id != shown_id) continue;
    const ImVec2 a = to_screen(m.from_px), b = to_screen(m.to_px);
    draw->AddLine(a, b, kMeasurement, 2.0f);
    Cross(draw, a, 5, kMeasurement);
    Cross(draw, b, 5, kMeasurement);
    if (!with_labels) continue;
    char label[64];
    std::snprintf(label, sizeof(label), "%.3f m +- %.1f mm", m.distance_m, 1000 * m.sigma_m);
    const ImVec2 mid(0.5f * (a.x + b.x) + 6, 0.5f * (a.y + b.y) - 18);
    const ImVec2 size = ImGui::CalcTextSize(label);
    draw->AddRectFilled(ImVec2(mid.x - 3, mid.y - 1),
                        ImVec2(mid.x + size.x + 3, mid.y + size.y + 1), IM_COL32(0, 0, 0, 170),
                        3.0f);
    draw->AddText(mid, IM_COL32(255, 255, 255, 255), label);
  }
  if (s.pending.active && s.pending.keyframe_index == s.shown.index) {
    const ImVec2 a = to_screen(s.pending.from_px);
    Cross(draw, a, 7, kPending);
    if (s.image_view.hovered) draw->AddLine(a, to_screen(s.image_view.hover_px), kPending, 1.0f);
  }
}

}  // namespace

void DrawImageOverlays(ImDrawList* draw, const AppState& s, const ScreenFromPixelFn& to_screen,
                       bool with_labels) {
  if (s.shown.index < 0) return;
  if (s.mode == Mode::kRegister) DrawWizardImageOverlay(draw, s, to_screen, with_labels);
  if (!s.db) return;
  Windows(draw, s, to_screen);
  Outline(draw, s, to_screen);
  Measurements(draw, s, to_screen, with_labels);
}

}  // namespace plumbline::app
