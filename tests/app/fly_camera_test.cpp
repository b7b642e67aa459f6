// The fly-through camera (src/app/fly_camera.hpp): it starts with exactly the orbit camera's view,
// moves speed * dt along the view, its right and the up axis whatever the frame rate, looks the
// way the mouse goes, keeps the up axis up, and projects like the orbit camera.
#include "fly_camera.hpp"

#include <gtest/gtest.h>

namespace plumbline::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

FlyCamera SceneCamera(const glm::dvec3& up = {0, 1, 0}) {
  FlyCamera fly;
  fly.SetScene(up, {-1, 0, -8}, {16, 10, 0});
  return fly;
}

void ExpectNear(const glm::dvec3& a, const glm::dvec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(FlyCamera, StartsWithTheOrbitCamerasView) {
  for (const glm::dvec3& up : {glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)}) {
    ViewCamera orbit;
    orbit.SetUp(up);
    orbit.Fit({-1, 0, -8}, {16, 10, 0});
    orbit.Orbit(40, -25);
    FlyCamera fly = SceneCamera(up);
    fly.StartAt(orbit);
    const ScreenRect viewport{320, 0, 640, 802};
    for (const glm::dvec3& p : {glm::dvec3(0, 0, 0), glm::dvec3(16, 10, 0), glm::dvec3(3, 4, -5)}) {
      const glm::dvec4 a = orbit.ClipFromCad(viewport) * glm::dvec4(p, 1);
      const glm::dvec4 b = fly.ClipFromCad(viewport) * glm::dvec4(p, 1);
      // Same screen point (the depth range differs: the fly camera's near plane is fixed).
      EXPECT_NEAR(a.x / a.w, b.x / b.w, 1e-9);
      EXPECT_NEAR(a.y / a.w, b.y / b.w, 1e-9);
    }
  }
}

TEST(FlyCamera, MovesSpeedTimesDtWhateverTheFrameRate) {
  FlyCamera fly = SceneCamera();
  fly.SetPose({0, 2, 10}, 0.3, -0.2);
  const glm::dvec3 start = fly.eye(), forward = fly.Forward();
  // One second at 2 m/s: at 60 Hz, at 7 Hz, in one step.
  for (int frames : {60, 7, 1}) {
    fly.SetPose(start, 0.3, -0.2);
    for (int i = 0; i < frames; ++i) fly.Move({1, 0, 0}, 2.0, 1.0 / frames);
    ExpectNear(fly.eye(), start + 2.0 * forward, 1e-12);
  }
  // Right is horizontal and to the right of the view; up is the up axis; diagonals are not faster.
  fly.SetPose(start, 0.3, -0.2);
  fly.Move({0, 1, 0}, 1.0, 1.0);
  EXPECT_NEAR(fly.eye().y, start.y, 1e-12);
  EXPECT_NEAR(glm::dot(fly.eye() - start, forward), 0.0, 1e-12);
  EXPECT_GT(glm::dot(glm::cross(fly.eye() - start, forward), glm::dvec3(0, 1, 0)),
            0.0);  // right x forward = up
  fly.SetPose(start, 0.3, -0.2);
  fly.Move({0, 0, -1}, 1.5, 2.0);
  ExpectNear(fly.eye(), start - glm::dvec3(0, 3, 0), 1e-12);
  fly.SetPose(start, 0.3, -0.2);
  fly.Move({1, 1, 1}, 1.0, 1.0);
  EXPECT_NEAR(glm::length(fly.eye() - start), 1.0, 1e-12);
  fly.Move({}, 1.0, 1.0);  // nothing held: stays
  fly.Move({1, 0, 0}, 1.0, 0.0);
  EXPECT_NEAR(glm::length(fly.eye() - start), 1.0, 1e-12);
}

TEST(FlyCamera, LooksTheWayTheMouseGoesAndKeepsUpUp) {
  FlyCamera fly = SceneCamera();
  fly.SetPose({0, 2, 10}, -kPi / 2, 0);  // yaw -90 deg from east (+x) towards north (-z): facing +z
  const glm::dvec3 before = fly.Forward();
  fly.Look(50, 0);  // mouse right: turn right
  EXPECT_GT(glm::dot(fly.Forward() - before, fly.Right()), 0.0);
  EXPECT_NEAR(fly.Forward().y, 0.0, 1e-12);
  fly.Look(0, 80);  // mouse down: look down
  EXPECT_LT(fly.Forward().y, 0.0);
  fly.Look(0, 1e6);  // never past straight down
  EXPECT_GT(fly.pitch_rad(), -kPi / 2);
  // The up axis stays up on screen: the view's x axis is horizontal.
  const glm::dmat4 view_from_cad = fly.ViewFromCad();
  EXPECT_NEAR(view_from_cad[1][0], 0.0, 1e-12);  // row 0 (view x) . cad y
  EXPECT_EQ(ScaledFlySpeed(1.0, 1), kFlySpeedStep);
  EXPECT_EQ(ScaledFlySpeed(1.0, -1e3), kFlyMinSpeed);
  EXPECT_EQ(ScaledFlySpeed(1.0, 1e3), kFlyMaxSpeed);
}

}  // namespace
}  // namespace plumbline::app
