// The 3D view's camera: an orbit around a target point in the CAD frame (metres), with the CAD
// model's up axis kept up. Screen coordinates are window pixels, x right, y down from the window's
// top-left corner (as GLFW and ImGui report the mouse); pixel (i, j) covers [i, i+1) x [j, j+1).
//
// Matrices follow OpenGL: clip_from_view * view_from_cad * p_in_cad, NDC in [-1, 1]^3.
#pragma once

#include <optional>

#include <glm/glm.hpp>

namespace plumbline::app {

// A rectangle of the window, screen pixels (y down).
struct ScreenRect {
  float x = 0, y = 0, width = 0, height = 0;
  bool Contains(float px, float py) const {
    return px >= x && py >= y && px < x + width && py < y + height;
  }
};

struct PickRay {
  glm::dvec3 origin_in_cad{0.0}, direction_in_cad{0.0, 0.0, -1.0};  // direction unit length
};

class ViewCamera {
 public:
  // The model's up axis (CadModel::up_axis); the orbit keeps it vertical on screen.
  void SetUp(const glm::dvec3& up);
  // Looks at the whole box from a raised three-quarter view; sets the clipping range from its size.
  void Fit(const glm::dvec3& box_min, const glm::dvec3& box_max);
  // Looks at `centre` along -outward (from the outside of a face), from far enough away that a
  // sphere of `radius` around it fills about half of the view.
  void LookAt(const glm::dvec3& centre, const glm::dvec3& outward, double radius);
  // Puts the eye at `eye` looking along `forward` (unit or not) with a vertical field of view of
  // fov_y_rad (a BCF viewpoint's camera), orbiting a target `target_distance` ahead. The orbit
  // keeps the up axis up: a camera rolled about its view direction is shown unrolled, and one
  // looking straight up or down is tilted to the orbit's pitch limit.
  void SetPose(const glm::dvec3& eye, const glm::dvec3& forward, double fov_y_rad,
               double target_distance);

  // Mouse gestures, in screen pixels.
  void Orbit(double dx_px, double dy_px);
  void Pan(double dx_px, double dy_px, double viewport_height_px);
  void Zoom(double wheel_steps);  // > 0 moves closer

  glm::dvec3 Eye() const;
  const glm::dvec3& target() const { return target_; }
  double distance() const { return distance_; }
  double yaw_rad() const { return yaw_rad_; }
  double pitch_rad() const { return pitch_rad_; }
  double fov_y_rad() const { return fov_y_rad_; }
  double near_m() const;
  double far_m() const;

  glm::dmat4 ViewFromCad() const;
  glm::dmat4 ClipFromView(double aspect) const;
  glm::dmat4 ClipFromCad(const ScreenRect& viewport) const;

  // The ray from the eye through a screen point of `viewport`, in the CAD frame.
  PickRay RayThrough(double screen_x, double screen_y, const ScreenRect& viewport) const;
  // A CAD point -> screen point; nullopt behind the eye.
  std::optional<glm::dvec2> ToScreen(const glm::dvec3& p_in_cad, const ScreenRect& viewport) const;

 private:
  glm::dvec3 Forward() const;  // from the eye to the target, unit
  glm::dvec3 up_{0.0, 1.0, 0.0}, east_{1.0, 0.0, 0.0}, north_{0.0, 0.0, -1.0};
  glm::dvec3 target_{0.0};
  double distance_ = 10, yaw_rad_ = 0.6, pitch_rad_ = 0.35, fov_y_rad_ = 0.7854;
  double scene_radius_ = 10;
};

}  // namespace plumbline::app
