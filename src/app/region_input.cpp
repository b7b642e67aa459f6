#include "region_input.hpp"

#include <imgui.h>

#include <algorithm>

namespace plumbline::app {
namespace {

constexpr float kClickSlopPxSqr = 9.0f;  // as view_input.cpp: less is a click, more a drag

}  // namespace

bool RegionInput::Handle(AppState& s, Controller& c, bool over) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!pressed) {
    if (!over || !io.KeyShift || !ImGui::IsMouseClicked(0) || !s.db || s.mode == Mode::kRegister)
      return false;
    pressed = true;
    start_x = io.MousePos.x;
    start_y = io.MousePos.y;
  }
  const bool drag = io.MouseDragMaxDistanceSqr[0] >= kClickSlopPxSqr;
  // The box, clipped to the view (a drag may leave it).
  const ScreenRect& v = s.view3d;
  const float x1 = std::clamp(io.MousePos.x, v.x, v.x + v.width);
  const float y1 = std::clamp(io.MousePos.y, v.y, v.y + v.height);
  const ScreenRect box = RectFromCorners(start_x, start_y, x1, y1);
  if (io.MouseDown[0]) {
    if (drag) {
      const bool remove = io.KeyCtrl;
      ImDrawList* draw = ImGui::GetForegroundDrawList();
      const ImVec2 a(box.x, box.y), b(box.x + box.width, box.y + box.height);
      draw->AddRectFilled(a, b, remove ? IM_COL32(220, 60, 60, 40) : IM_COL32(20, 200, 150, 40));
      draw->AddRect(a, b, remove ? IM_COL32(240, 80, 80, 255) : IM_COL32(20, 220, 160, 255), 0, 0,
                    1.5f);
    }
    return true;
  }
  // Released.
  pressed = false;
  if (!s.db) return true;
  if (drag) {
    c.SelectRegionBox(box, io.KeyCtrl);
  } else {
    const int element = ElementAtScreen(*s.db, s.camera, s.view3d, io.MousePos.x, io.MousePos.y);
    if (element >= 0) {
      c.ToggleRegionElement(element);
    } else {
      s.status = "region: nothing under the cursor";
    }
  }
  return true;
}

}  // namespace plumbline::app
