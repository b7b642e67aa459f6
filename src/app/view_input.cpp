#include "view_input.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

namespace plumbline::app {
namespace {

constexpr float kClickSlopPxSqr = 9.0f;

void Shortcuts(AppState& s, Controller& c) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) c.Save();
  if (io.WantTextInput || io.KeyCtrl) return;  // letters belong to the focused text field
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) c.FitView();
  if (ImGui::IsKeyPressed(GLFW_KEY_M, false)) {
    s.mode = s.mode == Mode::kMeasure ? Mode::kInspect : Mode::kMeasure;
    c.CancelPendingMeasurement();
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
    if (s.pending.active) {
      c.CancelPendingMeasurement();
    } else {
      c.ClearSelection();
    }
  }
}

}  // namespace

void ViewInput::Handle(AppState& s, Controller& c) {
  const ImGuiIO& io = ImGui::GetIO();
  // The fly-through owns the view and its keys while on (fly_input.hpp).
  if (fly_input.Handle(s, c)) {
    for (bool& p : pressed_in_view) p = false;
    return;
  }
  Shortcuts(s, c);
  const bool over = !io.WantCaptureMouse && s.view3d.Contains(io.MousePos.x, io.MousePos.y);
  // Shift+click and Shift+drag mark the inspection region (region_input.hpp).
  if (region_input.Handle(s, c, over)) return;
  for (int b = 0; b < 3; ++b) {
    if (ImGui::IsMouseClicked(b)) pressed_in_view[b] = over;
  }
  if (pressed_in_view[0] && ImGui::IsMouseReleased(0)) {
    pressed_in_view[0] = false;
    if (io.MouseDragMaxDistanceSqr[0] < kClickSlopPxSqr) {
      if (s.mode == Mode::kRegister) {
        c.WizardClickModel(io.MousePos.x, io.MousePos.y);
      } else {
        c.QueryAtScreen(io.MousePos.x, io.MousePos.y);
      }
    }
  }
  for (int b = 1; b < 3; ++b)
    if (!io.MouseDown[b]) pressed_in_view[b] = false;
  if (pressed_in_view[0] && io.MouseDown[0] && io.MouseDragMaxDistanceSqr[0] >= kClickSlopPxSqr)
    s.camera.Orbit(io.MouseDelta.x, io.MouseDelta.y);
  if ((pressed_in_view[1] && io.MouseDown[1]) || (pressed_in_view[2] && io.MouseDown[2]))
    s.camera.Pan(io.MouseDelta.x, io.MouseDelta.y, s.view3d.height);
  if (over && io.MouseWheel != 0) s.camera.Zoom(io.MouseWheel);
}

}  // namespace plumbline::app
