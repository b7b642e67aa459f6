#include "plumbline/registration/refine.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../../src/registration/point_to_plane_cost.hpp"

namespace plumbline {
namespace {

// An L-shaped pair of facades with a protruding column and a slab edge: enough surfaces in three
// directions to fix scale, rotation and translation.
CadModel Facades() {
  CadModel m;
  auto quad = [&m](const std::string& name, Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c,
                   Eigen::Vector3d d) {
    CadElement e;
    e.name = name;
    e.vertices = {a, b, c, d};
    e.triangles = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& v : e.vertices) e.bbox.extend(v);
    m.elements.push_back(e);
  };
  quad("south", {0, 0, 0}, {20, 0, 0}, {20, 10, 0}, {0, 10, 0});
  quad("east", {20, 0, 0}, {20, 0, -8}, {20, 10, -8}, {20, 10, 0});
  quad("column_front", {9.75, 0, 0.25}, {10.25, 0, 0.25}, {10.25, 10, 0.25}, {9.75, 10, 0.25});
  quad("column_side", {9.75, 0, 0}, {9.75, 0, 0.25}, {9.75, 10, 0.25}, {9.75, 10, 0});
  quad("slab_top", {0, 3.5, 0}, {20, 3.5, 0}, {20, 3.5, 0.4}, {0, 3.5, 0.4});
  return m;
}

struct Scene {
  CadModel cad = Facades();
  std::unique_ptr<RayCaster> caster;
  Camera camera;
  Sim3d cad_from_map;
  RefineInput input;
};

std::unique_ptr<Scene> MakeScene(double noise_m) {
  auto s = std::make_unique<Scene>();
  s->caster = std::make_unique<RayCaster>(s->cad);
  s->camera.width = 1920;
  s->camera.height = 1080;
  s->camera.fx = s->camera.fy = 1500;
  s->camera.cx = 959.5;
  s->camera.cy = 539.5;
  s->cad_from_map = Sim3d(
      2.7, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      {1.0, -2.0, 3.0});
  const Sim3d map_from_cad = s->cad_from_map.inverse();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, noise_m);
  for (int i = 0; i < 6000; ++i) {
    const CadElement& e = s->cad.elements[i % s->cad.elements.size()];
    const Eigen::Vector3d p = e.vertices[0] + u(rng) * (e.vertices[1] - e.vertices[0]) +
                              u(rng) * (e.vertices[3] - e.vertices[0]);
    s->input.points_in_map.push_back(map_from_cad * (p + Eigen::Vector3d(g(rng), g(rng), g(rng))));
  }
  // Clicks: a 1.83 m square on the south wall, seen from 8 m, consistent with the truth.
  const Rigid3d cam_from_cad(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())),
                             {-5, 2, 8});
  s->input.cad_points = {Eigen::Vector3d(4, 2.7, 0), {5.83, 2.7, 0}, {5.83, 0.9, 0}, {4, 0.9, 0}};
  for (int i = 0; i < 4; ++i)
    s->input.pixels0[i] = s->input.pixels1[i] =
        *s->camera.Project(cam_from_cad * s->input.cad_points[i]);
  s->input.cam0_from_map = s->input.cam1_from_map = TransformPose(cam_from_cad, map_from_cad);
  s->input.camera = &s->camera;
  s->input.scene = s->caster.get();
  s->input.anchor_in_map = map_from_cad * Eigen::Vector3d(4.9, 1.8, 0);
  return s;
}

// The point-to-plane residual's written-out Jacobian is automatic differentiation's of the same
// expression, for unit quaternions (as the manifold keeps them) and others, at many points.
TEST(RefineCost, ThePointToPlaneJacobianIsTheAutomaticOne) {
  using refine_detail::PointToPlane;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const PointToPlane f{Eigen::Vector3d(u(rng), u(rng), u(rng)) * 30,
                         Eigen::Vector3d(u(rng), u(rng), u(rng)) * 30,
                         Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(), 1 / 0.02};
    double log_s[1] = {0.3 * u(rng)};
    Eigen::Vector4d q(u(rng), u(rng), u(rng), u(rng));
    if (trial % 2 == 0) q.normalize();
    double t[3] = {5 * u(rng), 5 * u(rng), 5 * u(rng)};
    const double* params[3] = {log_s, q.data(), t};
    double r_fast, r_auto, j_fast[3][4], j_auto[3][4];
    double* jf[3] = {j_fast[0], j_fast[1], j_fast[2]};
    double* ja[3] = {j_auto[0], j_auto[1], j_auto[2]};
    refine_detail::PointToPlaneCost fast(f);
    ceres::AutoDiffCostFunction<PointToPlane, 1, 1, 4, 3> automatic(new PointToPlane(f));
    ASSERT_TRUE(fast.Evaluate(params, &r_fast, jf));
    ASSERT_TRUE(automatic.Evaluate(params, &r_auto, ja));
    EXPECT_NEAR(r_fast, r_auto, 1e-9 * std::max(1.0, std::abs(r_auto)));
    const int sizes[3] = {1, 4, 3};
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < sizes[b]; ++i) {
        const double scale = std::max(1.0, std::abs(j_auto[b][i]));
        worst = std::max(worst, std::abs(j_fast[b][i] - j_auto[b][i]) / scale);
        EXPECT_NEAR(j_fast[b][i], j_auto[b][i], 1e-9 * scale) << "block " << b << " entry " << i;
      }
  }
  std::printf("largest relative difference: %.2e\n", worst);
}

TEST(Refine, RecoversFromAFivePercentScaleErrorAndARotatedStart) {
  const auto s = MakeScene(0.01);
  // Start: Horn-like, anchored at the clicked window, 5 % too small, 1 degree off.
  const Sim3d& truth = s->cad_from_map;
  const double scale = truth.scale * 0.95;
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitY())) *
      truth.rotation;
  const Eigen::Vector3d anchor_cad = truth * s->input.anchor_in_map;
  const Sim3d start(scale, q, anchor_cad - scale * (q * s->input.anchor_in_map));
  const RefineReport r = RefineCadFromMap(s->input, start);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.cad_from_map.scale / truth.scale, 1.0, 5e-4);
  EXPECT_LT(RotationAngleDeg(r.cad_from_map.rotation, truth.rotation), 0.02);
  EXPECT_LT((r.cad_from_map.translation - truth.translation).norm(), 0.02);
  EXPECT_GT(r.inliers, 5000);
  EXPECT_GT(r.scale_sigma_rel, 0);
  EXPECT_LT(r.click_rms_px_keyframe0, 1.0);
  EXPECT_EQ(r.scale_starts, 11);
}

TEST(Refine, PointsAwayFromTheModelFailWithAMessage) {
  auto s = MakeScene(0.01);
  for (auto& p : s->input.points_in_map)
    p += Eigen::Vector3d(0, 100, 0);  // all 270 m off the model
  const RefineReport r = RefineCadFromMap(s->input, s->cad_from_map);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("not near"), std::string::npos) << r.message;
  s->input.points_in_map.resize(5);
  const RefineReport few = RefineCadFromMap(s->input, s->cad_from_map);
  EXPECT_FALSE(few.success);
  EXPECT_NE(few.message.find("too few"), std::string::npos) << few.message;
}

}  // namespace
}  // namespace plumbline
