#include "view_camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace plumbline::app {
namespace {

constexpr double kMaxPitchRad = 1.55;  // just short of straight down: lookAt needs a defined up
constexpr double kOrbitRadPerPx = 0.006;

}  // namespace

void ViewCamera::SetUp(const glm::dvec3& up) {
  up_ = glm::normalize(up);
  // Any horizontal pair completes the frame; prefer the CAD x axis as "east".
  glm::dvec3 x = std::abs(up_.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  east_ = glm::normalize(x - glm::dot(x, up_) * up_);
  north_ = glm::cross(up_, east_);
}

void ViewCamera::Fit(const glm::dvec3& box_min, const glm::dvec3& box_max) {
  target_ = 0.5 * (box_min + box_max);
  scene_radius_ = std::max(0.5 * glm::length(box_max - box_min), 0.1);
  // The sphere around the box fits the vertical field of view with some margin.
  distance_ = 1.15 * scene_radius_ / std::sin(0.5 * fov_y_rad_);
  yaw_rad_ = -2.3;  // looking from the south-east corner at the x and z = const facades
  pitch_rad_ = 0.35;
}

void ViewCamera::LookAt(const glm::dvec3& centre, const glm::dvec3& outward, double radius) {
  target_ = centre;
  glm::dvec3 d = glm::normalize(outward);
  // Keep a little elevation so that the up axis stays defined for a horizontal face.
  const double up_part =
      std::clamp(glm::dot(d, up_), -std::sin(kMaxPitchRad), std::sin(kMaxPitchRad));
  pitch_rad_ = std::asin(up_part);
  yaw_rad_ = std::atan2(glm::dot(d, north_), glm::dot(d, east_));
  distance_ = std::max(2.0 * radius / std::tan(0.5 * fov_y_rad_), 0.5);
}

void ViewCamera::SetPose(const glm::dvec3& eye, const glm::dvec3& forward, double fov_y_rad,
                         double target_distance) {
  const glm::dvec3 d = -glm::normalize(forward);  // from the target to the eye
  const double up_part =
      std::clamp(glm::dot(d, up_), -std::sin(kMaxPitchRad), std::sin(kMaxPitchRad));
  pitch_rad_ = std::asin(up_part);
  yaw_rad_ = std::atan2(glm::dot(d, north_), glm::dot(d, east_));
  fov_y_rad_ = std::clamp(fov_y_rad, 0.05, 2.5);
  distance_ = std::max(target_distance, 0.05);
  target_ = eye + distance_ * Forward();
}

void ViewCamera::Orbit(double dx_px, double dy_px) {
  yaw_rad_ -= dx_px * kOrbitRadPerPx;
  pitch_rad_ = std::clamp(pitch_rad_ + dy_px * kOrbitRadPerPx, -kMaxPitchRad, kMaxPitchRad);
}

void ViewCamera::Pan(double dx_px, double dy_px, double viewport_height_px) {
  // One pixel moves the target by the size of a pixel at the target's depth, so that the point
  // under the mouse follows it.
  const double metres_per_px =
      2.0 * distance_ * std::tan(0.5 * fov_y_rad_) / std::max(viewport_height_px, 1.0);
  const glm::dvec3 forward = Forward();
  const glm::dvec3 right = glm::normalize(glm::cross(forward, up_));
  const glm::dvec3 screen_up = glm::cross(right, forward);
  target_ += (-dx_px * right + dy_px * screen_up) * metres_per_px;
}

void ViewCamera::Zoom(double wheel_steps) {
  distance_ = std::clamp(distance_ * std::pow(0.85, wheel_steps), 0.05, 50.0 * scene_radius_);
}

glm::dvec3 ViewCamera::Forward() const {
  const glm::dvec3 from_target =
      std::cos(pitch_rad_) * (std::cos(yaw_rad_) * east_ + std::sin(yaw_rad_) * north_) +
      std::sin(pitch_rad_) * up_;
  return -from_target;
}

glm::dvec3 ViewCamera::Eye() const { return target_ - distance_ * Forward(); }

double ViewCamera::near_m() const { return std::max(0.01, 0.01 * distance_); }
double ViewCamera::far_m() const { return distance_ + 4.0 * scene_radius_ + 10.0; }

glm::dmat4 ViewCamera::ViewFromCad() const { return glm::lookAt(Eye(), target_, up_); }

glm::dmat4 ViewCamera::ClipFromView(double aspect) const {
  return glm::perspective(fov_y_rad_, std::max(aspect, 1e-3), near_m(), far_m());
}

glm::dmat4 ViewCamera::ClipFromCad(const ScreenRect& viewport) const {
  return ClipFromView(viewport.width / std::max(viewport.height, 1.0f)) * ViewFromCad();
}

PickRay ViewCamera::RayThrough(double screen_x, double screen_y, const ScreenRect& viewport) const {
  const double ndc_x = 2.0 * (screen_x - viewport.x) / viewport.width - 1.0;
  const double ndc_y = 1.0 - 2.0 * (screen_y - viewport.y) / viewport.height;
  const glm::dmat4 cad_from_clip = glm::inverse(ClipFromCad(viewport));
  glm::dvec4 far_point = cad_from_clip * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
  far_point /= far_point.w;
  PickRay ray;
  ray.origin_in_cad = Eye();
  ray.direction_in_cad = glm::normalize(glm::dvec3(far_point) - ray.origin_in_cad);
  return ray;
}

std::optional<glm::dvec2> ViewCamera::ToScreen(const glm::dvec3& p_in_cad,
                                               const ScreenRect& viewport) const {
  const glm::dvec4 clip = ClipFromCad(viewport) * glm::dvec4(p_in_cad, 1.0);
  if (clip.w <= 1e-9) return std::nullopt;
  const double ndc_x = clip.x / clip.w, ndc_y = clip.y / clip.w;
  return glm::dvec2(viewport.x + 0.5 * (ndc_x + 1.0) * viewport.width,
                    viewport.y + 0.5 * (1.0 - ndc_y) * viewport.height);
}

}  // namespace plumbline::app
