// The fly-through camera (issue 7 item 5): a free eye in the CAD frame (metres) that walks with
// WASD, rises and sinks with E/Q (Space/C), and looks around with the mouse, with the CAD model's
// up axis kept up. Same screen and matrix conventions as view_camera.hpp: OpenGL clip_from_view *
// view_from_cad, screen pixels y down, the view's vertical field of view that of the orbit camera.
//
// Yaw is measured in the horizontal plane from the up axis' "east" (CAD x when x is horizontal)
// towards "north" (up x east), pitch upwards from the horizontal; radians.
#pragma once

#include <glm/glm.hpp>

#include "view_camera.hpp"

namespace plumbline::app {

// Movement input of one frame: -1, 0 or +1 along each axis (keys held).
struct FlyMotion {
  int forward = 0;  // W +, S -
  int right = 0;    // D +, A -
  int up = 0;       // E/Space +, Q/C -
  bool any() const { return forward != 0 || right != 0 || up != 0; }
};

class FlyCamera {
 public:
  // The up axis and the scene's size (for the clipping range).
  void SetScene(const glm::dvec3& up, const glm::dvec3& box_min, const glm::dvec3& box_max);
  // Starts where the orbit camera is, looking where it looks: the first fly frame equals the last
  // orbit frame.
  void StartAt(const ViewCamera& orbit);
  void SetPose(const glm::dvec3& eye_in_cad, double yaw_rad, double pitch_rad);

  // Moves by speed * dt along the view direction (W/S, pitch included: a free flight), the
  // horizontal right (A/D) and the up axis (Q/E). Frame-rate independent: the caller passes the
  // frame's delta time, or a fixed one in scripts.
  void Move(const FlyMotion& motion, double speed_m_per_s, double dt_s);
  // Mouse-look, screen pixels: right turns right, down looks down.
  void Look(double dx_px, double dy_px);

  const glm::dvec3& eye() const { return eye_; }
  double yaw_rad() const { return yaw_rad_; }
  double pitch_rad() const { return pitch_rad_; }
  double fov_y_rad() const { return fov_y_rad_; }
  double near_m() const { return 0.05; }
  double far_m() const;
  glm::dvec3 Forward() const;  // unit
  glm::dvec3 Right() const;    // unit, horizontal

  glm::dmat4 ViewFromCad() const;
  glm::dmat4 ClipFromView(double aspect) const;
  glm::dmat4 ClipFromCad(const ScreenRect& viewport) const;

 private:
  glm::dvec3 up_{0.0, 1.0, 0.0}, east_{1.0, 0.0, 0.0}, north_{0.0, 0.0, -1.0};
  glm::dvec3 eye_{0.0}, scene_centre_{0.0};
  double scene_radius_ = 10;
  double yaw_rad_ = 0, pitch_rad_ = 0, fov_y_rad_ = 0.7854;
};

// The fly-through's part of the AppState.
struct FlyThrough {
  bool active = false;  // the 3D view shows the textured model through `camera`
  FlyCamera camera;
  double speed_m_per_s = 2.0;  // set from the model's size when a project opens
  // > 0: every fly frame advances by this many seconds instead of the measured frame time, so that
  // a script's path is the same on any machine (script command fly_dt).
  double fixed_dt_s = 0;
  bool moving = false;  // a movement key or a mouse-look drag is held: keep drawing frames
};

// Speed limits and the wheel's / +-'s factor per step.
inline constexpr double kFlyMinSpeed = 0.05, kFlyMaxSpeed = 200.0, kFlySpeedStep = 1.25;
double ScaledFlySpeed(double speed_m_per_s, double steps);

}  // namespace plumbline::app
