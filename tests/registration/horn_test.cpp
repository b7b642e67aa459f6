#include "plumbline/registration/horn.hpp"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

namespace plumbline {
namespace {

Sim3d RandomSim(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Quaterniond q(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
  return Sim3d(std::exp(2 * u(rng)), q, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20);
}

std::vector<Eigen::Vector3d> RandomPoints(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

TEST(Horn, RecoversAnExactSimilarity) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Sim3d b_from_a = RandomSim(rng);
    const auto a = RandomPoints(rng, 3 + trial % 10);
    std::vector<Eigen::Vector3d> b;
    for (const auto& p : a) b.push_back(b_from_a * p);
    const auto est = EstimateSimilarityHorn(a, b);
    ASSERT_TRUE(est.has_value());
    EXPECT_NEAR(est->scale, b_from_a.scale, 1e-9 * b_from_a.scale);
    EXPECT_LT(RotationAngleDeg(est->rotation, b_from_a.rotation), 1e-7);
    EXPECT_LT((est->translation - b_from_a.translation).norm(), 1e-8);
  }
}

TEST(Horn, FourCoplanarWindowCorners) {
  // The paper's case: four corners of one window (coplanar, a square) define the transform.
  const Sim3d b_from_a(
      2.7, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      {4, -1, 9});
  const std::vector<Eigen::Vector3d> a = {
      {0, 2.73, 0}, {1.83, 2.73, 0}, {1.83, 0.9, 0}, {0, 0.9, 0}};
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : a) b.push_back(b_from_a * p);
  const auto est = EstimateSimilarityHorn(a, b);
  ASSERT_TRUE(est.has_value());
  EXPECT_LT(RotationAngleDeg(est->rotation, b_from_a.rotation), 1e-7);
  EXPECT_NEAR(est->scale, 2.7, 1e-12);
}

TEST(Horn, AgreesWithEigenUmeyamaUnderNoise) {
  // Same rotation as Umeyama's SVD solution (both maximise sum b'.R a'); the scales differ by
  // design: Umeyama's is asymmetric, Horn's symmetric — both close to the truth.
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0, 0.01);
  for (int trial = 0; trial < 100; ++trial) {
    const Sim3d b_from_a = RandomSim(rng);
    const auto a = RandomPoints(rng, 20);
    std::vector<Eigen::Vector3d> b;
    Eigen::Matrix3Xd ma(3, a.size()), mb(3, a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      b.push_back(b_from_a * a[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      ma.col(i) = a[i];
      mb.col(i) = b[i];
    }
    const auto est = EstimateSimilarityHorn(a, b);
    ASSERT_TRUE(est.has_value());
    const Eigen::Matrix4d T = Eigen::umeyama(ma, mb, true);
    const double s_umeyama = T.topLeftCorner<3, 3>().col(0).norm();
    const Eigen::Quaterniond q_umeyama(Eigen::Matrix3d(T.topLeftCorner<3, 3>() / s_umeyama));
    EXPECT_LT(RotationAngleDeg(est->rotation, q_umeyama), 1e-6);
    EXPECT_NEAR(est->scale / s_umeyama, 1.0, 1e-3);
    // Noise of 1 cm on sets as small as 0.7 m (scale e^-2): a percent of scale error.
    EXPECT_NEAR(est->scale / b_from_a.scale, 1.0, 2e-2);
  }
}

TEST(Horn, ScaleIsSymmetric) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  const auto a = RandomPoints(rng, 12);
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : a)
    b.push_back(3.0 * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const auto ab = EstimateSimilarityHorn(a, b), ba = EstimateSimilarityHorn(b, a);
  ASSERT_TRUE(ab && ba);
  EXPECT_NEAR(ab->scale * ba->scale, 1.0, 1e-12);
  EXPECT_LT(RotationAngleDeg(ab->rotation, ba->rotation.conjugate()), 1e-9);
}

TEST(Horn, DegenerateSetsFail) {
  const std::vector<Eigen::Vector3d> collinear = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5}};
  const std::vector<Eigen::Vector3d> general = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<Eigen::Vector3d> coincident(4, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(EstimateSimilarityHorn(collinear, general));
  EXPECT_FALSE(EstimateSimilarityHorn(general, collinear));
  EXPECT_FALSE(EstimateSimilarityHorn(coincident, general));
  EXPECT_FALSE(EstimateSimilarityHorn({general[0], general[1]}, {general[0], general[1]}));
  EXPECT_FALSE(EstimateSimilarityHorn(general, {general[0], general[1], general[2]}));
  // Two distinct points repeated: still collinear.
  EXPECT_FALSE(EstimateSimilarityHorn({general[0], general[1], general[0], general[1]}, general));
}

}  // namespace
}  // namespace plumbline
