// The Controller's fly-through switch (issue 7 item 5): the 3D view changes to the textured model
// seen through the fly camera, and back. The orbit camera (state.camera) is not touched while
// flying, so leaving restores the inspection view exactly as it was.
#include "controller.hpp"

namespace plumbline::app {

void Controller::ToggleFlyThrough() {
  if (s_.fly.active) {
    LeaveFlyThrough();
  } else {
    EnterFlyThrough();
  }
}

void Controller::EnterFlyThrough() {
  if (s_.fly.active) return;
  if (!s_.db) {
    s_.status = "fly-through: no project is open";
    return;
  }
  if (s_.mode == Mode::kRegister) {
    s_.status = "fly-through: not while registering (the clicks are on the CAD model)";
    return;
  }
  if (!s_.texturing.has_model) {
    s_.status = s_.texturing.running
                    ? "fly-through: the texturing is still running"
                    : "fly-through: no textured model yet: Texture region first (Region panel)";
    return;
  }
  s_.fly.camera.StartAt(s_.camera);
  s_.fly.active = true;
  s_.fly.moving = false;
  // The keys and the speed are on the status bar while flying (panel_region.cpp).
  s_.status = "fly-through of the textured model";
}

void Controller::LeaveFlyThrough() {
  if (!s_.fly.active) return;
  s_.fly.active = false;
  s_.fly.moving = false;
  s_.status = "back to inspection";
}

void Controller::SetFlyTimeStep(double seconds) { s_.fly.fixed_dt_s = seconds; }

void Controller::SetFlySpeed(double m_per_s) { s_.fly.speed_m_per_s = m_per_s; }

void Controller::SetFlyPose(const glm::dvec3& eye_in_cad, double yaw_rad, double pitch_rad) {
  s_.fly.camera.SetPose(eye_in_cad, yaw_rad, pitch_rad);
}

}  // namespace plumbline::app
