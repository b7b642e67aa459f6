#include "fly_camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace plumbline::app {
namespace {

constexpr double kMaxPitchRad = 1.55;  // short of straight up or down: lookAt needs a defined up
constexpr double kLookRadPerPx = 0.004;
constexpr double kPi = 3.14159265358979323846;

}  // namespace

void FlyCamera::SetScene(const glm::dvec3& up, const glm::dvec3& box_min,
                         const glm::dvec3& box_max) {
  up_ = glm::normalize(up);
  // The same horizontal pair as ViewCamera::SetUp, so that yaw means the same in both.
  const glm::dvec3 x = std::abs(up_.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  east_ = glm::normalize(x - glm::dot(x, up_) * up_);
  north_ = glm::cross(up_, east_);
  scene_centre_ = 0.5 * (box_min + box_max);
  scene_radius_ = std::max(0.5 * glm::length(box_max - box_min), 0.1);
}

void FlyCamera::StartAt(const ViewCamera& orbit) {
  const glm::dvec3 forward = glm::normalize(orbit.target() - orbit.Eye());
  const double up_part = std::clamp(glm::dot(forward, up_), -1.0, 1.0);
  SetPose(orbit.Eye(), std::atan2(glm::dot(forward, north_), glm::dot(forward, east_)),
          std::asin(up_part));
}

void FlyCamera::SetPose(const glm::dvec3& eye_in_cad, double yaw_rad, double pitch_rad) {
  eye_ = eye_in_cad;
  yaw_rad_ = std::remainder(yaw_rad, 2 * kPi);
  pitch_rad_ = std::clamp(pitch_rad, -kMaxPitchRad, kMaxPitchRad);
}

glm::dvec3 FlyCamera::Forward() const {
  return std::cos(pitch_rad_) * (std::cos(yaw_rad_) * east_ + std::sin(yaw_rad_) * north_) +
         std::sin(pitch_rad_) * up_;
}

glm::dvec3 FlyCamera::Right() const {
  // Horizontal, also when looking steeply up or down.
  return std::sin(yaw_rad_) * east_ - std::cos(yaw_rad_) * north_;
}

void FlyCamera::Move(const FlyMotion& m, double speed_m_per_s, double dt_s) {
  if (!m.any() || dt_s <= 0) return;
  glm::dvec3 d = static_cast<double>(m.forward) * Forward() +
                 static_cast<double>(m.right) * Right() + static_cast<double>(m.up) * up_;
  // Diagonal moves are no faster than straight ones.
  d = glm::normalize(d);
  eye_ += d * (speed_m_per_s * dt_s);
}

void FlyCamera::Look(double dx_px, double dy_px) {
  SetPose(eye_, yaw_rad_ - dx_px * kLookRadPerPx, pitch_rad_ - dy_px * kLookRadPerPx);
}

double FlyCamera::far_m() const {
  return glm::length(eye_ - scene_centre_) + 4.0 * scene_radius_ + 10.0;
}

glm::dmat4 FlyCamera::ViewFromCad() const { return glm::lookAt(eye_, eye_ + Forward(), up_); }

glm::dmat4 FlyCamera::ClipFromView(double aspect) const {
  return glm::perspective(fov_y_rad_, std::max(aspect, 1e-3), near_m(), far_m());
}

glm::dmat4 FlyCamera::ClipFromCad(const ScreenRect& viewport) const {
  return ClipFromView(viewport.width / std::max(viewport.height, 1.0f)) * ViewFromCad();
}

double ScaledFlySpeed(double speed, double steps) {
  return std::clamp(speed * std::pow(kFlySpeedStep, steps), kFlyMinSpeed, kFlyMaxSpeed);
}

}  // namespace plumbline::app
