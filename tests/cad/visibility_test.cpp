#include "plumbline/cad/visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace plumbline {
namespace {

// Axis-aligned rectangle [x0, x1] x [y0, y1] in the plane z = depth, as two triangles.
CadElement Rectangle(const std::string& name, double x0, double x1, double y0, double y1,
                     double depth) {
  CadElement e;
  e.name = name;
  e.vertices = {{x0, y0, depth}, {x1, y0, depth}, {x1, y1, depth}, {x0, y1, depth}};
  e.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& v : e.vertices) e.bbox.extend(v);
  return e;
}

// A wall 8 m in front of a camera at the origin looking along +z, and a 1 m panel halfway that
// hides the wall around x = 2 m.
CadModel WallAndPanel() {
  CadModel m;
  m.elements.push_back(Rectangle("wall", -30, 30, -30, 30, 8.0));
  m.elements.push_back(Rectangle("panel", 0.5, 1.5, -0.5, 0.5, 4.0));
  return m;
}

// 640 x 480, f = 512 px: a point at x / z = k / 512 lands on a whole or half pixel exactly.
Camera TestCamera(double k1 = 0) {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 512;
  c.cx = 319.5;
  c.cy = 239.5;
  c.k1 = k1;
  return c;
}

VisibilityOptions Unguarded(double margin_px = 0) {
  VisibilityOptions o;
  o.guard_field_of_view = false;
  o.margin_px = margin_px;
  return o;
}

VisibilityOptions Guarded(double margin_px = 0) {
  VisibilityOptions o;
  o.margin_px = margin_px;
  return o;
}

class VisibilityTest : public ::testing::Test {
 protected:
  const CadModel model_ = WallAndPanel();
  const RayCaster scene_{model_};
  const Camera camera_ = TestCamera();
  const ImageProjector projector_{camera_};
  const KeyframeView view_{Rigid3d(), camera_, &projector_};
  const Eigen::Vector3d towards_camera_{0, 0, -1};
};

TEST_F(VisibilityTest, AWallPointInViewIsVisibleAtItsPixel) {
  for (const VisibilityOptions& o : {Guarded(), Unguarded()}) {
    const VisibilityResult r = Visibility(scene_, view_, {-2, 1, 8}, towards_camera_, o);
    EXPECT_EQ(r.why, Visible::kYes);
    EXPECT_TRUE(r.visible());
    EXPECT_EQ(r.pixel, Eigen::Vector2d(191.5, 303.5));  // 512 * (-1/4) + 319.5, 512 / 8 + 239.5
  }
  EXPECT_EQ(Visibility(scene_, view_, {0, 0, 8}, std::nullopt, Guarded()).pixel,
            Eigen::Vector2d(319.5, 239.5));
}

TEST_F(VisibilityTest, APointBehindTheCameraIsBehind) {
  EXPECT_EQ(Visibility(scene_, view_, {0, 0, -8}, std::nullopt, Guarded()).why, Visible::kBehind);
  EXPECT_EQ(Visibility(scene_, view_, {0, 0, -8}, std::nullopt, Unguarded()).why, Visible::kBehind);
  EXPECT_EQ(ProjectIntoView(view_, {1, 1, 0}, Unguarded()).why,
            Visible::kBehind);  // in the camera's plane
}

TEST_F(VisibilityTest, APointPastTheImageIsOutside) {
  // x / z = 1: u = 831.5, past the right edge (639.5).
  EXPECT_EQ(Visibility(scene_, view_, {8, 0, 8}, towards_camera_, Guarded()).why,
            Visible::kOutside);
  EXPECT_EQ(Visibility(scene_, view_, {8, 0, 8}, towards_camera_, Unguarded()).why,
            Visible::kOutside);
}

TEST_F(VisibilityTest, TheImageMarginIsInPixels) {
  const Eigen::Vector3d at_630(4.8515625, 0, 8);  // u = 512 * 621 / 1024 + 319.5 = 630 exactly
  for (bool guard : {true, false}) {
    VisibilityOptions o = guard ? Guarded(9) : Unguarded(9);  // the last 9 px start at 630.5
    EXPECT_EQ(ProjectIntoView(view_, at_630, o).why, Visible::kYes) << guard;
    EXPECT_EQ(ProjectIntoView(view_, at_630, o).pixel.x(), 630.0);
    o.margin_px = 10;  // the last 10 px end at 629.5
    EXPECT_EQ(ProjectIntoView(view_, at_630, o).why, Visible::kOutside) << guard;
  }
}

TEST_F(VisibilityTest, ANegativeMarginAcceptsABandAroundTheImage) {
  const Eigen::Vector3d at_700(5.9453125, 0, 8);  // u = 700, inside the guarded field of view
  EXPECT_EQ(ProjectIntoView(view_, at_700, Guarded(0)).why, Visible::kOutside);
  EXPECT_EQ(ProjectIntoView(view_, at_700, Guarded(-100)).why, Visible::kYes);
  EXPECT_EQ(ProjectIntoView(view_, at_700, Unguarded(-100)).why, Visible::kYes);
  EXPECT_TRUE(Guarded(-100).Check().ok());
}

TEST_F(VisibilityTest, TheFarEdgeIsInsideOnlyForTheGuardedProjector) {
  // u = 512 * 5 / 8 + 319.5 = 639.5 exactly: Camera::IsInside's image is half-open, the
  // ImageProjector's closed; each caller keeps the rule it had.
  const Eigen::Vector3d on_edge(5, 0, 8);
  EXPECT_FALSE(camera_.IsInside({639.5, 239.5}));
  EXPECT_EQ(ProjectIntoView(view_, on_edge, Unguarded()).why, Visible::kOutside);
  EXPECT_EQ(ProjectIntoView(view_, on_edge, Guarded()).why, Visible::kYes);
}

TEST_F(VisibilityTest, TheGuardRejectsWhatTheDistortionFoldsBackIntoTheImage) {
  // With k1 = -0.1 a point at x / z = 3 (far outside the field of view) distorts to x_d = 0.3,
  // u = 512 * 0.3 + 319.5 = 473.1, inside the image.
  const Camera barrel = TestCamera(-0.1);
  const ImageProjector projector(barrel);
  const KeyframeView view(Rigid3d(), barrel, &projector);
  const Eigen::Vector3d far_out(24, 0, 8);
  const VisibilityResult unguarded = ProjectIntoView(view, far_out, Unguarded());
  EXPECT_EQ(unguarded.why, Visible::kYes);
  EXPECT_NEAR(unguarded.pixel.x(), 473.1, 1e-9);
  EXPECT_EQ(ProjectIntoView(view, far_out, Guarded()).why, Visible::kOutside);
}

TEST_F(VisibilityTest, AnObliqueOrBackFacingSurfaceIsGrazing) {
  const Eigen::Vector3d p(0, 0, 8);
  auto tilted = [](double deg) {  // the wall's normal turned deg degrees about the y axis
    const double a = deg * std::numbers::pi / 180;
    return Eigen::Vector3d(std::sin(a), 0, -std::cos(a));
  };
  EXPECT_EQ(Visibility(scene_, view_, p, tilted(75), Guarded()).why, Visible::kYes);
  EXPECT_EQ(Visibility(scene_, view_, p, tilted(85), Guarded()).why,
            Visible::kGrazing);  // default 80 deg
  EXPECT_EQ(Visibility(scene_, view_, p, Eigen::Vector3d(0, 0, 1), Guarded()).why,
            Visible::kGrazing);
  VisibilityOptions steep = Guarded();
  steep.min_cos_grazing = std::cos(89 * std::numbers::pi / 180);
  EXPECT_EQ(Visibility(scene_, view_, p, tilted(85), steep).why, Visible::kYes);
  EXPECT_FALSE(FacesView(view_, p, tilted(85), Guarded()));
  // Without a normal nothing is grazing.
  EXPECT_EQ(Visibility(scene_, view_, p, std::nullopt, Guarded()).why, Visible::kYes);
}

TEST_F(VisibilityTest, GrazingIsTestedBeforeTheImage) {
  EXPECT_EQ(Visibility(scene_, view_, {0, 0, -8}, Eigen::Vector3d(0, 0, -1), Guarded()).why,
            Visible::kGrazing);
}

TEST_F(VisibilityTest, APointBehindThePanelIsOccludedAndKeepsItsPixel) {
  // The ray to (2, 0, 8) crosses z = 4 at x = 1, inside the panel.
  const VisibilityResult r = Visibility(scene_, view_, {2, 0, 8}, towards_camera_, Guarded());
  EXPECT_EQ(r.why, Visible::kOccluded);
  EXPECT_FALSE(r.visible());
  EXPECT_EQ(r.pixel, Eigen::Vector2d(447.5, 239.5));
  EXPECT_FALSE(Unoccluded(scene_, view_, {2, 0, 8}, Guarded()));
  EXPECT_TRUE(Unoccluded(scene_, view_, {-2, 0, 8}, Guarded()));
}

TEST_F(VisibilityTest, TheOcclusionMarginDecidesForAPointJustBehindAFace) {
  const Eigen::Vector3d behind_wall(0, 0, 8.01);  // 1 cm behind the wall
  VisibilityOptions o = Guarded();
  o.occlusion_margin_m = 0.02;  // the ray stops at 7.99 m, before the wall
  EXPECT_EQ(Visibility(scene_, view_, behind_wall, std::nullopt, o).why, Visible::kYes);
  o.occlusion_margin_m = 0.005;  // it reaches 8.005 m, past the wall
  EXPECT_EQ(Visibility(scene_, view_, behind_wall, std::nullopt, o).why, Visible::kOccluded);
}

TEST_F(VisibilityTest, AMatrixViewAndAPoseViewAgree) {
  const Rigid3d pose(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      Eigen::Vector3d(0.5, -0.2, 1));
  const KeyframeView from_pose(pose, camera_, &projector_);
  const KeyframeView from_matrix(pose.R(), pose.translation, pose.Center(), camera_, &projector_);
  EXPECT_EQ(from_pose.centre, pose.Center());
  const Eigen::Vector3d p(-1, 0.5, 8);
  EXPECT_LT((from_pose.InCamera(p) - from_matrix.InCamera(p)).norm(), 1e-12);
  EXPECT_LT((from_matrix.cam_from_cad * p - from_pose.InCamera(p)).norm(), 1e-12);
  const VisibilityResult a = Visibility(scene_, from_pose, p, std::nullopt, Guarded());
  const VisibilityResult b = Visibility(scene_, from_matrix, p, std::nullopt, Guarded());
  EXPECT_EQ(a.why, b.why);
  EXPECT_LT((a.pixel - b.pixel).norm(), 1e-9);
}

TEST_F(VisibilityTest, TheGuardedProjectionNeedsAProjector) {
  const KeyframeView bare(Rigid3d(), camera_);
  EXPECT_THROW(ProjectIntoView(bare, {0, 0, 8}, Guarded()), std::logic_error);
  EXPECT_EQ(ProjectIntoView(bare, {0, 0, 8}, Unguarded()).why, Visible::kYes);
}

TEST(VisibilityOptions, CheckRejectsNegativeAndNonFiniteValues) {
  EXPECT_TRUE(VisibilityOptions{}.Check().ok());
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(VisibilityOptions{.margin_px = nan}.Check().ok());
  EXPECT_FALSE(VisibilityOptions{.margin_px = -inf}.Check().ok());
  EXPECT_FALSE(VisibilityOptions{.occlusion_margin_m = -0.01}.Check().ok());
  EXPECT_FALSE(VisibilityOptions{.occlusion_margin_m = inf}.Check().ok());
  EXPECT_FALSE(VisibilityOptions{.min_cos_grazing = -0.1}.Check().ok());
  EXPECT_FALSE(VisibilityOptions{.min_cos_grazing = 1.5}.Check().ok());
  EXPECT_FALSE(VisibilityOptions{.min_cos_grazing = nan}.Check().ok());
  const Status bad = VisibilityOptions{.occlusion_margin_m = -1}.Check();
  EXPECT_NE(bad.error().message.find("occlusion_margin_m"), std::string::npos);
}

}  // namespace
}  // namespace plumbline
