#include "plumbline/registration/triangulation.hpp"

#include <gtest/gtest.h>

namespace plumbline {
namespace {

Camera DistortedCamera() {
  Camera c;
  c.width = 1920;
  c.height = 1080;
  c.fx = c.fy = 1500;
  c.cx = 959.5;
  c.cy = 539.5;
  c.k1 = -0.06;
  c.k2 = 0.012;
  return c;
}

TEST(Triangulation, ExactPixelsGiveTheExactPoint) {
  const Camera cam = DistortedCamera();
  const Rigid3d cam0;  // identity
  const Rigid3d cam1(Eigen::Quaterniond(Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitY())),
                     {-1.0, 0.05, 0.1});
  for (const Eigen::Vector3d X :
       {Eigen::Vector3d(0.5, -0.3, 6), Eigen::Vector3d(-2, 1, 12), Eigen::Vector3d(3, 1.5, 9)}) {
    const Triangulated t =
        TriangulateTwoView(cam, cam0, *cam.Project(cam0 * X), cam1, *cam.Project(cam1 * X));
    ASSERT_TRUE(t.ok) << t.message;
    EXPECT_LT((t.point_in_world - X).norm(), 1e-9);
    EXPECT_LT(t.reprojection_error_px.maxCoeff(), 1e-6);
    EXPECT_GT(t.parallax_deg, 1.0);
  }
}

TEST(Triangulation, TooLittleParallaxOrBehindFails) {
  const Camera cam = DistortedCamera();
  const Rigid3d cam0;
  const Rigid3d cam1(Eigen::Quaterniond::Identity(), {-0.01, 0, 0});  // 1 cm baseline
  const Eigen::Vector3d X(0.2, 0.1, 10);
  Triangulated t =
      TriangulateTwoView(cam, cam0, *cam.Project(cam0 * X), cam1, *cam.Project(cam1 * X));
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.message.find("parallax"), std::string::npos);
  // Pixels that only intersect behind the cameras (diverging rays).
  const Rigid3d cam2(Eigen::Quaterniond::Identity(), {-1.0, 0, 0});
  t = TriangulateTwoView(cam, cam0, {900, 540}, cam2, {1100, 540});
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.message.find("behind"), std::string::npos) << t.message;
}

}  // namespace
}  // namespace plumbline
