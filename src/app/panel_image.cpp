#include <algorithm>
#include <cmath>
#include <filesystem>

#include <imgui.h>

#include "image_overlays.hpp"
#include "panels.hpp"

namespace plumbline::app {
namespace {

constexpr float kClickSlopPxSqr = 9.0f;  // a press that moves further is a drag, not a click

ImVec2 Im(const Eigen::Vector2d& v) {
  return ImVec2(static_cast<float>(v.x()), static_cast<float>(v.y()));
}
Eigen::Vector2d Eig(const ImVec2& v) { return Eigen::Vector2d(v.x, v.y); }

bool ClickedWithLeft(bool button_pressed) {
  return button_pressed && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
         ImGui::GetIO().MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < kClickSlopPxSqr;
}

void Header(const AppState& s) {
  if (s.shown.index < 0 || !ShownMap(s)) {
    ImGui::TextDisabled("No keyframe: click an element on the model.");
  } else {
    const Keyframe& k = ShownMap(s)->keyframes[s.shown.index];
    ImGui::Text("keyframe %lld  %s  %dx%d", static_cast<long long>(k.id),
                std::filesystem::path(s.shown.image_path).filename().c_str(), s.shown.width,
                s.shown.height);
  }
  if (s.mode == Mode::kRegister) {
    const char* what =
        s.wizard.session && s.wizard.session->kind == WizardKind::kPlace ? "Place" : "Register";
    if (s.wizard.pixels.size() < 4)
      ImGui::TextColored(ImVec4(0.4f, 0.9f, 1, 1), "%s: click corner %zu of 4 in this keyframe",
                         what, s.wizard.pixels.size() + 1);
    else
      ImGui::TextColored(ImVec4(0.4f, 0.9f, 1, 1), "%s: 4 corners clicked (Undo changes the last)",
                         what);
  } else if (s.mode == Mode::kMeasure) {
    ImGui::TextColored(ImVec4(1, 0.9f, 0.2f, 1),
                       s.pending.active ? "Measure: click the second point (Esc cancels)"
                                        : "Measure: click the first point");
  } else {
    ImGui::TextDisabled("Inspect: wheel zooms, drag pans; M to measure");
  }
}

// Zoom, pan and clicks on the image; `pressed` is the invisible button's result this frame.
void ImageInput(AppState& s, Controller& c, bool pressed, const Eigen::Vector2d& area_centre) {
  ImageView& iv = s.image_view;
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d mouse = Eig(io.MousePos);
  iv.hovered = ImGui::IsItemHovered();
  if (iv.hovered) {
    iv.hover_px = iv.PixelFromScreen(mouse);
    iv.magnifier_px = iv.hover_px;
    iv.magnifier_valid = true;
  }
  if (ClickedWithLeft(pressed)) c.ClickImage(iv.PixelFromScreen(mouse));
  if (ImGui::IsItemActive()) {
    const bool dragging = ImGui::IsMouseDragging(ImGuiMouseButton_Left, 3.0f) ||
                          ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) ||
                          ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f);
    if (dragging) iv.centre_px -= Eig(io.MouseDelta) / iv.zoom;
  }
  if (iv.hovered && io.MouseWheel != 0) {
    // The image point under the mouse stays under it.
    const Eigen::Vector2d under = iv.PixelFromScreen(mouse);
    iv.zoom = std::clamp(iv.zoom * std::pow(1.25f, io.MouseWheel), 0.02f, 64.0f);
    iv.centre_px = under - (mouse - area_centre) / iv.zoom;
  }
}

void Magnifier(AppState& s, Controller& c, const GlTexture* tex, float size) {
  ImageView& iv = s.image_view;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const bool pressed = ImGui::InvisibleButton("##magnifier", ImVec2(size, size));
  iv.magnifier = {p0.x, p0.y, size, size};
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemHovered() && io.MouseWheel != 0)
    iv.magnification = std::clamp(iv.magnification * std::pow(2.0f, io.MouseWheel), 2.0f, 32.0f);
  const ImVec2 p1(p0.x + size, p0.y + size);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(p0, p1, IM_COL32(20, 20, 20, 255));
  if (tex && s.shown.loaded && iv.magnifier_valid) {
    // A click inside the magnifier lands at 1/magnification-pixel precision.
    if (ClickedWithLeft(pressed)) c.ClickImage(iv.PixelFromMagnifier(Eig(io.MousePos)));
    const double half = 0.5 * size / iv.magnification;
    const Eigen::Vector2d lo = iv.magnifier_px + Eigen::Vector2d(0.5 - half, 0.5 - half);
    const Eigen::Vector2d hi = iv.magnifier_px + Eigen::Vector2d(0.5 + half, 0.5 + half);
    const ImVec2 uv0(static_cast<float>(lo.x() / tex->width()),
                     static_cast<float>(lo.y() / tex->height()));
    const ImVec2 uv1(static_cast<float>(hi.x() / tex->width()),
                     static_cast<float>(hi.y() / tex->height()));
    draw->PushClipRect(p0, p1, true);
    draw->AddImage(tex->imgui_id(), p0, p1, uv0, uv1);
    DrawImageOverlays(
        draw, s, [&iv](const Eigen::Vector2d& px) { return Im(iv.MagnifierFromPixel(px)); }, false);
    const ImVec2 mid(p0.x + 0.5f * size, p0.y + 0.5f * size);
    const ImU32 cross = IM_COL32(255, 255, 0, 220);
    draw->AddLine(ImVec2(p0.x, mid.y), ImVec2(mid.x - 4, mid.y), cross);
    draw->AddLine(ImVec2(mid.x + 4, mid.y), ImVec2(p1.x, mid.y), cross);
    draw->AddLine(ImVec2(mid.x, p0.y), ImVec2(mid.x, mid.y - 4), cross);
    draw->AddLine(ImVec2(mid.x, mid.y + 4), ImVec2(mid.x, p1.y), cross);
    draw->PopClipRect();
  }
  draw->AddRect(p0, p1, IM_COL32(160, 160, 160, 255));
}

void MagnifierInfo(const AppState& s) {
  const ImageView& iv = s.image_view;
  ImGui::BeginGroup();
  ImGui::Text("magnifier %.0fx (wheel on it)", iv.magnification);
  if (iv.magnifier_valid) ImGui::Text("pixel %.2f, %.2f", iv.magnifier_px.x(), iv.magnifier_px.y());
  ImGui::TextDisabled("Aim in the image, then click in\nthe magnifier for a subpixel point.");
  if (s.pending.active)
    ImGui::Text("first point %.2f, %.2f", s.pending.from_px.x(), s.pending.from_px.y());
  if (!s.measurements.empty()) {
    const ProjectMeasurement& m = s.measurements.back();
    ImGui::Text("last: %.4f m +- %.1f mm", m.distance_m, 1000 * m.sigma_m);
  }
  ImGui::EndGroup();
}

}  // namespace

void DrawImagePanel(AppState& s, Controller& c, const Layout& layout, const GlTexture* tex) {
  ImGui::SetNextWindowPos(ImVec2(layout.right.x, layout.right.y));
  ImGui::SetNextWindowSize(ImVec2(layout.right.width, layout.right.height));
  ImGui::Begin(
      "Image", nullptr,
      FixedPanelFlags() | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  Header(s);
  ImageView& iv = s.image_view;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float magnifier_size =
      std::clamp(std::min(0.45f * avail.x, 0.35f * avail.y), 80.0f, 220.0f);
  const ImVec2 area_size(
      std::max(avail.x, 1.0f),
      std::max(avail.y - magnifier_size - ImGui::GetStyle().ItemSpacing.y, 1.0f));
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const bool pressed =
      ImGui::InvisibleButton("##image", area_size,
                             ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                 ImGuiButtonFlags_MouseButtonMiddle);
  iv.area = {p0.x, p0.y, area_size.x, area_size.y};
  const Eigen::Vector2d area_centre(p0.x + 0.5 * area_size.x, p0.y + 0.5 * area_size.y);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + area_size.x, p0.y + area_size.y);
  draw->AddRectFilled(p0, p1, IM_COL32(12, 12, 14, 255));
  const bool have_image = tex && s.shown.loaded && s.shown.width > 0;
  if (have_image) {
    if (iv.zoom <= 0) {  // fit
      iv.zoom = std::min(area_size.x / s.shown.width, area_size.y / s.shown.height);
      iv.centre_px = Eigen::Vector2d(0.5 * (s.shown.width - 1), 0.5 * (s.shown.height - 1));
    }
    // screen = area_centre + (pixel - centre_px) * zoom, so origin (the image's top-left edge,
    // pixel -0.5) follows; input uses the mapping the engineer is looking at.
    iv.origin = area_centre - (iv.centre_px + Eigen::Vector2d(0.5, 0.5)) * iv.zoom;
    ImageInput(s, c, pressed, area_centre);
    iv.origin = area_centre - (iv.centre_px + Eigen::Vector2d(0.5, 0.5)) * iv.zoom;
    const Eigen::Vector2d image_end =
        iv.origin + Eigen::Vector2d(s.shown.width, s.shown.height) * iv.zoom;
    draw->PushClipRect(p0, p1, true);
    draw->AddImage(tex->imgui_id(), Im(iv.origin), Im(image_end));
    DrawImageOverlays(
        draw, s, [&iv](const Eigen::Vector2d& px) { return Im(iv.ScreenFromPixel(px)); }, true);
    draw->PopClipRect();
  } else {
    iv.hovered = false;
    const char* text = s.shown.loading          ? "loading ..."
                       : !s.shown.error.empty() ? s.shown.error.c_str()
                                                : "";
    draw->PushClipRect(p0, p1, true);
    draw->AddText(nullptr, 0, ImVec2(p0.x + 10, p0.y + 10), IM_COL32(230, 120, 120, 255), text,
                  nullptr, area_size.x - 20);
    draw->PopClipRect();
  }
  Magnifier(s, c, have_image ? tex : nullptr, magnifier_size);
  ImGui::SameLine();
  MagnifierInfo(s);
  ImGui::End();
}

}  // namespace plumbline::app
