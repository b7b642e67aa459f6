// The 3D view's camera (src/app/view_camera.hpp): the pick ray through a projected point passes
// through that point, Fit sees the whole box, LookAt looks at the face from outside, and the
// gestures move the camera the way the hand does.
#include <gtest/gtest.h>

#include <glm/gtc/constants.hpp>

#include "view_camera.hpp"

namespace plumbline::app {
namespace {

double DistanceToRay(const PickRay& ray, const glm::dvec3& p) {
  const glm::dvec3 v = p - ray.origin_in_cad;
  return glm::length(v - glm::dot(v, ray.direction_in_cad) * ray.direction_in_cad);
}

TEST(ViewCamera, RayThroughTheProjectionOfAPointHitsIt) {
  ViewCamera camera;
  camera.Fit({-1, 0, -8}, {16, 10, 0});
  camera.Orbit(37, -12);
  const ScreenRect viewport{320, 20, 640, 480};
  const glm::dvec3 points[] = {{0, 0, 0}, {16, 10, 0}, {8, 5, -4}, {-1, 2, -8}};
  for (const glm::dvec3& p : points) {
    const std::optional<glm::dvec2> s = camera.ToScreen(p, viewport);
    ASSERT_TRUE(s);
    EXPECT_LT(DistanceToRay(camera.RayThrough(s->x, s->y, viewport), p), 1e-9);
  }
}

TEST(ViewCamera, FitSeesTheWholeBoxAndTheCentreIsInTheMiddle) {
  ViewCamera camera;
  const glm::dvec3 lo(-1, 0, -8), hi(16, 10, 0);
  camera.Fit(lo, hi);
  const ScreenRect viewport{0, 0, 800, 600};
  const std::optional<glm::dvec2> centre = camera.ToScreen(0.5 * (lo + hi), viewport);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x, 400, 1e-6);
  EXPECT_NEAR(centre->y, 300, 1e-6);
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    const std::optional<glm::dvec2> s = camera.ToScreen(corner, viewport);
    ASSERT_TRUE(s);
    EXPECT_TRUE(viewport.Contains(static_cast<float>(s->x), static_cast<float>(s->y)))
        << "corner " << i << " at " << s->x << ", " << s->y;
  }
}

TEST(ViewCamera, LookAtViewsTheFaceFromOutsideAndKeepsUpUp) {
  ViewCamera camera;
  camera.SetUp({0, 1, 0});
  camera.LookAt({5, 2, 0}, {0, 0, 1}, 1.0);
  const glm::dvec3 eye = camera.Eye();
  EXPECT_GT(eye.z, 1.0);  // in front of a face whose outward normal is +z
  EXPECT_NEAR(eye.x, 5, 1e-9);
  const ScreenRect viewport{0, 0, 400, 400};
  const std::optional<glm::dvec2> above = camera.ToScreen({5, 3, 0}, viewport);
  const std::optional<glm::dvec2> centre = camera.ToScreen({5, 2, 0}, viewport);
  ASSERT_TRUE(above && centre);
  EXPECT_LT(above->y, centre->y);  // higher in CAD is higher on screen (y down)
}

TEST(ViewCamera, GesturesMoveTheCamera) {
  ViewCamera camera;
  camera.Fit({0, 0, 0}, {10, 10, 10});
  const double distance = camera.distance();
  camera.Zoom(2);
  EXPECT_NEAR(camera.distance(), distance * 0.85 * 0.85, 1e-9);
  // Panning right by one viewport width moves the target left by the view's width at its depth.
  const glm::dvec3 target = camera.target();
  const ScreenRect viewport{0, 0, 600, 600};
  const std::optional<glm::dvec2> before = camera.ToScreen(target, viewport);
  camera.Pan(100, 0, viewport.height);
  const std::optional<glm::dvec2> after = camera.ToScreen(target, viewport);
  ASSERT_TRUE(before && after);
  EXPECT_NEAR(after->x - before->x, 100, 1e-6);  // the point under the mouse follows it
  EXPECT_NEAR(after->y, before->y, 1e-6);
  const double pitch = camera.pitch_rad();
  camera.Orbit(0, 10000);  // far past straight down: clamped
  EXPECT_LT(camera.pitch_rad(), glm::half_pi<double>());
  EXPECT_GT(camera.pitch_rad(), pitch);
}

}  // namespace
}  // namespace plumbline::app
