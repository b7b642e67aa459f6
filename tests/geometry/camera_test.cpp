#include "plumbline/geometry/camera.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

namespace plumbline {
namespace {

Camera DroneCamera() {
  Camera c;
  c.width = 1920;
  c.height = 1080;
  c.fx = 1500;
  c.fy = 1502;
  c.cx = 961.3;
  c.cy = 538.7;
  c.k1 = -0.08;
  c.k2 = 0.03;
  c.p1 = 0.0004;
  c.p2 = -0.0003;
  c.k3 = -0.004;
  return c;
}

TEST(Camera, ProjectMatchesOpenCvProjectPoints) {
  const Camera c = DroneCamera();
  std::vector<cv::Point3d> pts;
  for (double x = -4; x <= 4; x += 2)
    for (double y = -2; y <= 2; y += 1) pts.push_back({x, y, 7.5});
  cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Mat dist = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
  std::vector<cv::Point2d> cv_px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, cv_px);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto px = c.Project({pts[i].x, pts[i].y, pts[i].z});
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), cv_px[i].x, 1e-9);
    EXPECT_NEAR(px->y(), cv_px[i].y, 1e-9);
  }
}

TEST(Camera, UnprojectInvertsProjectAcrossTheImage) {
  const Camera c = DroneCamera();
  double worst = 0;
  for (int v = 0; v < c.height; v += 60)
    for (int u = 0; u < c.width; u += 60) {
      const Eigen::Vector2d px(u, v);
      const Eigen::Vector3d ray = c.RayFromPixel(px);
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      const auto back = c.Project(ray * 9.0);
      ASSERT_TRUE(back.has_value());
      worst = std::max(worst, (*back - px).norm());
    }
  EXPECT_LT(worst, 1e-8);
}

TEST(Camera, UndistortPixelMatchesOpenCv) {
  const Camera c = DroneCamera();
  cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Mat dist = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
  std::vector<cv::Point2d> in = {{10, 10}, {1900, 1070}, {960, 540}, {300, 800}}, out;
  // OpenCV's undistortPoints iterates a fixed 5 times by default; ask for convergence.
  cv::undistortPoints(
      in, out, K, dist, cv::noArray(), K,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector2d u = c.UndistortPixel({in[i].x, in[i].y});
    EXPECT_NEAR(u.x(), out[i].x, 1e-6);
    EXPECT_NEAR(u.y(), out[i].y, 1e-6);
  }
}

TEST(Camera, BehindTheCameraDoesNotProject) {
  EXPECT_FALSE(DroneCamera().Project({0, 0, -1}).has_value());
  EXPECT_FALSE(DroneCamera().Project({1, 0, 0}).has_value());
}

TEST(Camera, InsideUsesPixelCentreConvention) {
  const Camera c = DroneCamera();
  EXPECT_TRUE(c.IsInside({-0.49, -0.49}));
  EXPECT_FALSE(c.IsInside({-0.51, 5}));
  EXPECT_TRUE(c.IsInside({1919.49, 1079.49}));
  EXPECT_FALSE(c.IsInside({1919.5, 10}));
}

TEST(Camera, ValidateNamesWhatIsWrong) {
  Camera c = DroneCamera();
  EXPECT_EQ(c.Validate(), "");
  c.fx = 0;
  EXPECT_NE(c.Validate().find("focal"), std::string::npos);
  c = DroneCamera();
  c.width = 0;
  EXPECT_NE(c.Validate().find("size"), std::string::npos);
}

}  // namespace
}  // namespace plumbline
