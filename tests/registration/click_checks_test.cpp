// The checks that refuse clicks an alignment does not support (click_checks.hpp), on known
// configurations: a square, collinear and nearly collinear clicks, a corner moved by a known
// distance, a map mostly off the model.
#include "plumbline/registration/click_checks.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace plumbline {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

const std::array<Vector2d, 4> kSquarePixels{Vector2d(800, 300), Vector2d(1200, 300),
                                            Vector2d(1200, 700), Vector2d(800, 700)};
const std::array<Vector3d, 4> kWindow{Vector3d(0, 2, 0), Vector3d(2, 2, 0), Vector3d(2, 0, 0),
                                      Vector3d(0, 0, 0)};

TEST(ClickChecks, SpreadOfKnownQuadrilaterals) {
  EXPECT_NEAR(QuadSpread(kSquarePixels), 0.5, 1e-12);  // side^2 / (sqrt 2 side)^2
  EXPECT_NEAR(QuadSpread(kWindow), 0.5, 1e-12);
  // A 100 x 1 px sliver: area 100 over extent^2 = 100.005^2.
  const std::array<Vector2d, 4> sliver{Vector2d(0, 0), Vector2d(100, 0), Vector2d(100, 1),
                                       Vector2d(0, 1)};
  EXPECT_NEAR(QuadSpread(sliver), 100.0 / (100 * 100 + 1), 1e-12);
  const std::array<Vector2d, 4> line{Vector2d(0, 0), Vector2d(1, 1), Vector2d(2, 2),
                                     Vector2d(5, 5)};
  EXPECT_EQ(QuadSpread(line), 0);
}

TEST(ClickChecks, NearlyCollinearClicksAreRefusedNamingTheClicksNearTheLine) {
  EXPECT_EQ(CheckClickSpread(kSquarePixels, 0.02), "");
  // Clicks 2 and 4 within 3 px of the diagonal from click 1 to click 3.
  std::array<Vector2d, 4> px = kSquarePixels;
  const Vector2d d = (px[2] - px[0]).normalized(), across(-d.y(), d.x());
  px[1] = px[0] + 0.3 * (px[2] - px[0]) + 3 * across;
  px[3] = px[0] + 0.7 * (px[2] - px[0]) - 2 * across;
  const std::string m = CheckClickSpread(px, 0.02);
  EXPECT_NE(m.find("click 2 (pixel 918, 422) and click 4 (pixel 1081, 579) lie within 3.0 px of "
                   "the line through clicks 1 and 3"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("collinear"), std::string::npos) << m;
  EXPECT_EQ(CheckClickSpread(px, 0), "");  // off
  // CAD points along one edge, 1 cm off it.
  std::array<Vector3d, 4> cad{Vector3d(0, 0, 0), Vector3d(1, 0.01, 0), Vector3d(2, 0, 0),
                              Vector3d(3, 0, 0)};
  const std::string c = CheckCadSpread(cad, 0.02);
  EXPECT_NE(
      c.find(
          "CAD point 2 and CAD point 3 lie within 0.010 m of the line through CAD points 1 and 4"),
      std::string::npos)
      << c;
  EXPECT_EQ(CheckCadSpread(kWindow, 0.02), "");
}

TEST(ClickChecks, ACornerFarFromItsCadCornerIsRefusedByName) {
  // The map is the CAD frame scaled by 1/2 and shifted; the true alignment undoes it.
  const Sim3d cad_from_map(2.0, Eigen::Quaterniond::Identity(), Vector3d(1, -1, 0.5));
  std::array<Vector3d, 4> in_map;
  for (int i = 0; i < 4; ++i) in_map[i] = cad_from_map.inverse() * kWindow[i];
  EXPECT_EQ(CheckCornerOffsets(in_map, kWindow, kSquarePixels, cad_from_map, 0.25), "");
  // Click 3's corner triangulated on the next window, 4 m along the facade (2 m in the map).
  in_map[2] += Vector3d(2, 0, 0);
  const std::string m = CheckCornerOffsets(in_map, kWindow, kSquarePixels, cad_from_map, 0.25);
  // Size = the diagonal 2.83 m; 25 % of it 0.71 m.
  EXPECT_NE(m.find("click 3 (pixel 1200, 700): after the alignment the corner triangulated "
                   "from it lies 4.00 m from its CAD corner (at most 0.71 m"),
            std::string::npos)
      << m;
  EXPECT_EQ(CheckCornerOffsets(in_map, kWindow, kSquarePixels, cad_from_map, INFINITY), "");
}

// A wall of 10 x 6 m in the plane z = 0 (the window's), and a second one 4 m behind it: a box's
// front and back, as a building has.
CadModel TwoWalls() {
  CadModel m;
  for (double z : {0.0, -4.0}) {
    CadElement wall;
    wall.name = "wall";
    wall.vertices = {Vector3d(-4, -2, z), Vector3d(6, -2, z), Vector3d(6, 4, z),
                     Vector3d(-4, 4, z)};
    wall.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
    m.elements.push_back(wall);
  }
  return m;
}

TEST(ClickChecks, CornersSeenFromBehindTheModelAreRefused) {
  const CadModel model = TwoWalls();
  const RayCaster scene(model);
  // In front of the wall (+z) the corners are seen; 6 m behind the front wall (beyond the back
  // wall, where a mirrored alignment puts the camera) all four are hidden.
  EXPECT_EQ(CheckCornersSeen(kWindow, kSquarePixels, Vector3d(1, 1, 6), scene, 2, 0.05), "");
  const std::string m =
      CheckCornersSeen(kWindow, kSquarePixels, Vector3d(1, 1, -6), scene, 2, 0.05);
  EXPECT_NE(m.find("click 1 (pixel 800, 300) and 3 other clicks: after the alignment keyframe 0 "
                   "would see their CAD corners through the model"),
            std::string::npos)
      << m;
  EXPECT_EQ(CheckCornersSeen(kWindow, kSquarePixels, Vector3d(1, 1, -6), scene, 4, 0.05), "");
}

TEST(ClickChecks, AnUpsideDownKeyframeIsRefused) {
  Camera cam;
  cam.width = 1920, cam.height = 1080, cam.fx = cam.fy = 1000, cam.cx = 960, cam.cy = 540;
  // Looking along -z at the window from 5 m, upright: the camera's y (down) is the model's -y.
  const Eigen::Quaterniond upright(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  const Rigid3d cam_from_cad(upright, upright * -Vector3d(1, 1, 5));
  EXPECT_NEAR(ImageUpAngleDeg(cam_from_cad, Vector3d::UnitY()), 0, 1e-9);
  std::array<Vector2d, 4> px;
  for (int i = 0; i < 4; ++i) px[i] = *cam.Project(cam_from_cad * kWindow[i]);
  EXPECT_EQ(CheckUpright(cam_from_cad, Vector3d::UnitY(), 135, kWindow, px, cam), "");
  // Rolled half a turn about its axis: what CAD corners rotated by two places give.
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(M_PI, Vector3d::UnitZ()));
  const Rigid3d rolled(roll * upright, roll * cam_from_cad.translation);
  EXPECT_NEAR(ImageUpAngleDeg(rolled, Vector3d::UnitY()), 180, 1e-9);
  const std::string m = CheckUpright(rolled, Vector3d::UnitY(), 135, kWindow, px, cam);
  EXPECT_NE(m.find("keyframe 0 is upside down (its image's up is 180 degrees from the model's up"),
            std::string::npos)
      << m;
  // A quarter turn (CAD corners rotated by one place) is refused at the default 70 degrees; a
  // limit above 90 lets a photo taken sideways through.
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  const Rigid3d sideways(quarter * upright, quarter * cam_from_cad.translation);
  EXPECT_NEAR(ImageUpAngleDeg(sideways, Vector3d::UnitY()), 90, 1e-9);
  const std::string s = CheckUpright(sideways, Vector3d::UnitY(), 70, kWindow, px, cam);
  EXPECT_NE(s.find("keyframe 0 is on its side (its image's up is 90 degrees"), std::string::npos)
      << s;
  EXPECT_EQ(CheckUpright(sideways, Vector3d::UnitY(), 135, kWindow, px, cam), "");
  // Pitched 60 degrees down at the facade, not rolled: upright enough.
  const Eigen::Quaterniond pitch(Eigen::AngleAxisd(M_PI / 3, Vector3d::UnitX()));
  const Rigid3d looking_down(pitch * upright, pitch * cam_from_cad.translation);
  EXPECT_NEAR(ImageUpAngleDeg(looking_down, Vector3d::UnitY()), 60, 1e-9);
  EXPECT_EQ(CheckUpright(looking_down, Vector3d::UnitY(), 70, kWindow, px, cam), "");
}

TEST(ClickChecks, AMapOffTheModelIsRefusedNamingTheWorstReprojectedClick) {
  const CadModel model = TwoWalls();
  const RayCaster scene(model);
  // Ten points, map frame = CAD frame / 2: seven on the front wall, three 2 m in front of it.
  const Sim3d cad_from_map(2.0, Eigen::Quaterniond::Identity(), Vector3d::Zero());
  std::vector<Vector3d> in_map;
  for (int i = 0; i < 10; ++i) in_map.push_back(Vector3d(0.2 * i, 0.5, i < 7 ? 0.0 : 1.0));
  EXPECT_DOUBLE_EQ(FractionNearModel(in_map, cad_from_map, scene, 0.5, 2000), 0.7);
  EXPECT_DOUBLE_EQ(FractionNearModel(in_map, cad_from_map, scene, 2.5, 2000), 1.0);
  // Every second point (0, 2, 4, 6 on the wall, 8 off it).
  EXPECT_DOUBLE_EQ(FractionNearModel(in_map, cad_from_map, scene, 0.5, 5), 0.8);
  Camera cam;
  cam.width = 1920, cam.height = 1080, cam.fx = cam.fy = 1000, cam.cx = 960, cam.cy = 540;
  const Eigen::Quaterniond upright(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  const Rigid3d cam0_from_cad(upright, upright * -Vector3d(1, 1, 5));
  std::array<Vector2d, 4> px;
  for (int i = 0; i < 4; ++i) px[i] = *cam.Project(cam0_from_cad * kWindow[i]);
  EXPECT_EQ(CheckMapOnModel(0.7, 0.5, 0.5, kWindow, px, cam, cam0_from_cad), "");
  px[1] += Vector2d(0, 50);  // click 2 is 50 px off its corner
  const std::string m = CheckMapOnModel(0.3, 0.5, 0.5, kWindow, px, cam, cam0_from_cad);
  EXPECT_NE(m.find("click 2 (pixel 1160, 390): after the alignment its CAD corner lands 50 px "
                   "from it, and only 30.0 % of the map points lie within 0.50 m of the model"),
            std::string::npos)
      << m;
  EXPECT_EQ(CheckMapOnModel(0.3, 0, 0.5, kWindow, px, cam, cam0_from_cad), "");
}

}  // namespace
}  // namespace plumbline
