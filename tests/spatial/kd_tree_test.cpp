#include "plumbline/spatial/kd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace plumbline {
namespace {

TEST(KdTree, NearestAndRadiusMatchBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 5000; ++i)
    pts.emplace_back(u(rng), u(rng), 0.1 * u(rng));    // flat, like a facade
  for (int i = 0; i < 50; ++i) pts.push_back(pts[i]);  // duplicates
  const KdTree tree(pts);
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    int best = -1;
    double best_d = 1e300;
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      if ((pts[i] - p).norm() < best_d) best_d = (pts[i] - p).norm(), best = i;
    const auto n = tree.Nearest(p);
    ASSERT_TRUE(n);
    EXPECT_NEAR(n->distance, best_d, 1e-12);
    EXPECT_EQ(n->index, best);  // ties go to the lowest index
    std::vector<int> brute;
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      if ((pts[i] - p).norm() <= 1.5) brute.push_back(i);
    std::vector<int> got = tree.Radius(p, 1.5);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, brute);
  }
}

// A tree this large builds its halves on two threads; the answers are the brute force's still.
TEST(KdTree, ALargeTreeBuiltInTwoHalvesMatchesBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-100, 100);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 250000; ++i) pts.emplace_back(u(rng), 0.2 * u(rng), u(rng));
  for (int i = 0; i < 1000; ++i) pts.push_back(pts[7 * i]);  // duplicates: ties to the lowest
  const KdTree tree(pts);
  EXPECT_EQ(tree.size(), pts.size());
  EXPECT_EQ(tree.point(123), pts[123]);
  for (int q = 0; q < 200; ++q) {
    // Half the queries on a point itself (an exact tie with its duplicate, if it has one).
    const Eigen::Vector3d p = q % 2 ? pts[97 * q] : Eigen::Vector3d(u(rng), u(rng), u(rng));
    int best = -1;
    double best_sq = 1e300;
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      if ((pts[i] - p).squaredNorm() < best_sq) best_sq = (pts[i] - p).squaredNorm(), best = i;
    const auto n = tree.Nearest(p);
    ASSERT_TRUE(n);
    EXPECT_EQ(n->index, best);
    EXPECT_NEAR(n->distance, std::sqrt(best_sq), 1e-12);
    std::vector<int> brute;
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      if ((pts[i] - p).norm() <= 3.0) brute.push_back(i);
    std::vector<int> got = tree.Radius(p, 3.0);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, brute);
  }
}

TEST(KdTree, EmptyAndSingle) {
  EXPECT_FALSE(KdTree().Nearest({0, 0, 0}));
  EXPECT_TRUE(KdTree().Radius({0, 0, 0}, 1).empty());
  const KdTree one({Eigen::Vector3d(1, 2, 3)});
  EXPECT_EQ(one.Nearest({0, 0, 0})->index, 0);
  EXPECT_NEAR(one.Nearest({1, 2, 4})->distance, 1.0, 1e-15);
}

}  // namespace
}  // namespace plumbline
