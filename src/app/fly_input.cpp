#include "fly_input.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace plumbline::app {
namespace {

int Held(int key_a, int key_b = -1) {
  return ImGui::IsKeyDown(key_a) || (key_b >= 0 && ImGui::IsKeyDown(key_b)) ? 1 : 0;
}

}  // namespace

bool FlyInput::Handle(AppState& s, Controller& c) {
  const ImGuiIO& io = ImGui::GetIO();
  // Letters belong to a focused text field; Ctrl+letter is a shortcut.
  const bool keys_free = !io.WantTextInput && !io.KeyCtrl;
  if (!s.fly.active) {
    looking = false;
    if (!keys_free || !ImGui::IsKeyPressed(GLFW_KEY_T, false)) return false;
    c.EnterFlyThrough();
    return s.fly.active;
  }
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) c.Save();
  if (keys_free &&
      (ImGui::IsKeyPressed(GLFW_KEY_T, false) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false))) {
    looking = false;
    c.LeaveFlyThrough();
    return true;
  }

  const bool over = !io.WantCaptureMouse && s.view3d.Contains(io.MousePos.x, io.MousePos.y);
  double steps = over ? io.MouseWheel : 0.0;
  if (keys_free) {
    // With key repeat: holding + keeps speeding up.
    steps += ImGui::IsKeyPressed(GLFW_KEY_EQUAL, true) + ImGui::IsKeyPressed(GLFW_KEY_KP_ADD, true);
    steps -=
        ImGui::IsKeyPressed(GLFW_KEY_MINUS, true) + ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT, true);
  }
  if (steps != 0) {
    s.fly.speed_m_per_s = ScaledFlySpeed(s.fly.speed_m_per_s, steps);
    char text[64];
    std::snprintf(text, sizeof(text), "fly speed %.2f m/s", s.fly.speed_m_per_s);
    s.status = text;
  }

  if (over && (ImGui::IsMouseClicked(0) || ImGui::IsMouseClicked(1))) looking = true;
  if (!io.MouseDown[0] && !io.MouseDown[1]) looking = false;
  if (looking) s.fly.camera.Look(io.MouseDelta.x, io.MouseDelta.y);

  FlyMotion motion;
  if (keys_free) {
    motion.forward = Held(GLFW_KEY_W) - Held(GLFW_KEY_S);
    motion.right = Held(GLFW_KEY_D) - Held(GLFW_KEY_A);
    motion.up = Held(GLFW_KEY_E, GLFW_KEY_SPACE) - Held(GLFW_KEY_Q, GLFW_KEY_C);
  }
  double dt_s =
      s.fly.fixed_dt_s > 0 ? s.fly.fixed_dt_s : std::min<double>(io.DeltaTime, kFlyMaxDtS);
  // The window slept until the key went down: the frame's delta time is the sleep, not the time
  // the key was held.
  if (s.fly.fixed_dt_s <= 0 && !s.fly.moving) dt_s = std::min(dt_s, 1.0 / 60);
  s.fly.camera.Move(motion, s.fly.speed_m_per_s, dt_s);
  s.fly.moving = motion.any() || looking;
  return true;
}

}  // namespace plumbline::app
