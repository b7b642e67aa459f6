#include "plumbline/cad/ray_caster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <thread>

namespace plumbline {
namespace {

// Axis-aligned square in the plane z = depth, centre (cx, cy), half side h, as two triangles
// (0,1,2) and (0,2,3).
CadElement Quad(const std::string& name, double cx, double cy, double h, double depth) {
  CadElement e;
  e.name = name;
  e.vertices = {{cx - h, cy - h, depth},
                {cx + h, cy - h, depth},
                {cx + h, cy + h, depth},
                {cx - h, cy + h, depth}};
  e.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& v : e.vertices) e.bbox.extend(v);
  return e;
}

// Element 0: large quad far away (z = 5); element 1: small quad nearer (z = 2), so that the
// nearest hit along +z through the middle is the second element.
CadModel TwoQuads(double x0 = 0, double y0 = 0, double z0 = 0) {
  CadModel m;
  m.elements.push_back(Quad("far", x0, y0, 1.0, z0 + 5.0));
  m.elements.push_back(Quad("near", x0, y0, 0.5, z0 + 2.0));
  return m;
}

// The hit point rebuilt from the reported triangle and Embree's (u, v).
Eigen::Vector3d FromBarycentric(const CadModel& m, const RayHit& hit) {
  const CadElement& e = m.elements[hit.element];
  const Eigen::Vector3i& t = e.triangles[hit.triangle];
  const double u = hit.barycentric.x(), v = hit.barycentric.y();
  return (1 - u - v) * e.vertices[t[0]] + u * e.vertices[t[1]] + v * e.vertices[t[2]];
}

TEST(RayCaster, NearestHitIsTheSecondElement) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  const Eigen::Vector3d origin(0.25, -0.3, 0);
  const auto hit = caster.FirstHit(origin, Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->element, 1);
  EXPECT_NEAR(hit->distance, 2.0, 1e-12);
  EXPECT_LT((hit->point - Eigen::Vector3d(0.25, -0.3, 2.0)).norm(), 1e-12);
  EXPECT_LT((hit->normal - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);  // faces the origin
  // (0.25, -0.3) lies below the diagonal y = x from corner 0 to corner 2: triangle (0, 1, 2).
  EXPECT_EQ(hit->triangle, 0);
  EXPECT_LT((FromBarycentric(m, *hit) - hit->point).norm(), 1e-6);
}

TEST(RayCaster, HitsTheFarElementOutsideTheNearOne) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  const auto hit = caster.FirstHit({0.6, 0.8, 0}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->element, 0);
  EXPECT_NEAR(hit->distance, 5.0, 1e-12);
  EXPECT_EQ(hit->triangle, 1);  // above the diagonal: triangle (0, 2, 3)
  EXPECT_LT((FromBarycentric(m, *hit) - Eigen::Vector3d(0.6, 0.8, 5)).norm(), 1e-6);
}

TEST(RayCaster, NormalFacesTheOriginFromBehindToo) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  const auto hit = caster.FirstHit({0, 0, 10}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->element, 0);
  EXPECT_NEAR(hit->distance, 5.0, 1e-12);
  EXPECT_LT((hit->normal - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
}

TEST(RayCaster, DirectionIsNormalisedSoDistanceIsInMetres) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  // Oblique ray from (0, 0, 0) towards (0.3, 0.4, 2): length sqrt(0.09 + 0.16 + 4).
  const Eigen::Vector3d dir(0.3 * 7, 0.4 * 7, 2 * 7);
  const auto hit = caster.FirstHit(Eigen::Vector3d::Zero(), dir);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->element, 1);
  EXPECT_NEAR(hit->distance, std::sqrt(0.09 + 0.16 + 4.0), 1e-12);
  EXPECT_LT((hit->point - Eigen::Vector3d(0.3, 0.4, 2)).norm(), 1e-12);
}

TEST(RayCaster, Misses) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  EXPECT_FALSE(caster.FirstHit({0, 0, 0}, {0, 0, -1}).has_value());  // away from both
  EXPECT_FALSE(caster.FirstHit({3, 0, 0}, {0, 0, 1}).has_value());   // beside both
  EXPECT_FALSE(caster.FirstHit({0, 0, 1}, {1, 0, 0}).has_value());   // parallel, between
}

TEST(RayCaster, RangeLimitsTheSearch) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  const Eigen::Vector3d o(0, 0, 0), up(0, 0, 1);
  EXPECT_FALSE(caster.FirstHit(o, up, 0.0, 1.5).has_value());  // t_max before the near quad
  const auto near = caster.FirstHit(o, up, 0.0, 3.0);
  ASSERT_TRUE(near.has_value());
  EXPECT_EQ(near->element, 1);
  const auto far = caster.FirstHit(o, up, 2.5, 10.0);  // t_min past the near quad
  ASSERT_TRUE(far.has_value());
  EXPECT_EQ(far->element, 0);
  EXPECT_NEAR(far->distance, 5.0, 1e-12);
  EXPECT_FALSE(caster.FirstHit(o, up, 2.5, 4.9).has_value());
  // t_max is in metres even when the direction is not unit length.
  EXPECT_FALSE(caster.FirstHit(o, 10 * up, 0.0, 1.9).has_value());
}

TEST(RayCaster, Occlusion) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  const Eigen::Vector3d o(0, 0, 0), up(0, 0, 1);
  EXPECT_FALSE(caster.Occluded(o, up, 0.0, 1.9));
  EXPECT_TRUE(caster.Occluded(o, up, 0.0, 2.1));
  EXPECT_TRUE(caster.Occluded(o, 10 * up, 0.0, 2.1));  // metres, not units of |direction|
  EXPECT_FALSE(caster.Occluded(o, 10 * up, 0.0, 1.9));
  EXPECT_FALSE(caster.Occluded(o, up, 2.1, 4.9));  // between the quads
  EXPECT_TRUE(caster.Occluded({0.8, 0, 0}, up, 0.0, 5.1));
  EXPECT_FALSE(caster.Occluded({0.8, 0, 0}, up, 0.0, 4.9));
  EXPECT_FALSE(caster.Occluded(o, -up, 0.0, 100.0));
}

TEST(RayCaster, EmptyModelNeverHits) {
  const CadModel empty;
  const RayCaster caster(empty);
  EXPECT_FALSE(caster.FirstHit({0, 0, 0}, {0, 0, 1}).has_value());
  EXPECT_FALSE(caster.Occluded({0, 0, 0}, {0, 0, 1}, 0, 1e30));

  CadModel no_triangles;
  no_triangles.elements.push_back(CadElement{});
  const RayCaster caster2(no_triangles);
  EXPECT_FALSE(caster2.FirstHit({0, 0, 0}, {0, 0, 1}).has_value());
}

TEST(RayCaster, ElementIndexSurvivesElementsWithoutTriangles) {
  CadModel m;
  m.elements.push_back(CadElement{});  // nothing to attach: geomID 0 stays unused
  m.elements.push_back(Quad("only", 0, 0, 1, 3));
  const RayCaster caster(m);
  const auto hit = caster.FirstHit({0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->element, 1);
}

TEST(RayCaster, GeoreferencedCoordinatesKeepMillimetres) {
  // UTM-like coordinates: float alone resolves only ~0.5 m at 5e6.
  const double x0 = 512345.678, y0 = 5412345.321, z0 = 231.5;
  const CadModel m = TwoQuads(x0, y0, z0);
  const RayCaster caster(m);
  const Eigen::Vector3d origin(x0 + 0.123, y0 - 0.0456, z0);
  const auto hit = caster.FirstHit(origin, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->element, 1);
  EXPECT_NEAR(hit->distance, 2.0, 1e-6);
  EXPECT_LT((hit->point - Eigen::Vector3d(x0 + 0.123, y0 - 0.0456, z0 + 2)).norm(), 1e-6);
}

TEST(RayCaster, ConcurrentQueriesAgreeWithSerialOnes) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-1.5, 1.5);
  std::vector<Eigen::Vector3d> origins(4000);
  for (auto& o : origins) o = Eigen::Vector3d(xy(rng), xy(rng), 0);
  auto cast = [&](std::size_t i) {
    const auto hit = caster.FirstHit(origins[i], {0, 0, 1});
    return hit ? hit->element : -1;
  };
  std::vector<int> serial(origins.size());
  for (std::size_t i = 0; i < origins.size(); ++i) serial[i] = cast(i);
  std::vector<int> parallel(origins.size(), -2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < origins.size(); i += 4) parallel[i] = cast(i);
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(parallel, serial);
  // And the answers are the geometric truth.
  for (std::size_t i = 0; i < origins.size(); ++i) {
    const Eigen::Vector3d& o = origins[i];
    const double r = o.head<2>().cwiseAbs().maxCoeff();
    const int want = r < 0.499 ? 1 : (r > 0.501 && r < 0.999) ? 0 : r > 1.001 ? -1 : -3;
    if (want != -3) {
      EXPECT_EQ(serial[i], want) << o.transpose();
    }
  }
}

// FirstHits traces a stream (Embree's packets): every ray gets what FirstHit gives it alone.
TEST(RayCaster, AStreamOfRaysHitsWhatEachRayHitsAlone) {
  const CadModel m = TwoQuads(0.3, -0.2, 1.0);
  const RayCaster caster(m);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-0.5, 0.5);
  const Eigen::Vector3d origin(1.2, -0.17,
                               0.2);        // off-centre: the near quad hides part of the far one
  std::vector<Eigen::Vector3d> dirs(5003);  // not a multiple of a packet's width
  for (auto& d : dirs) d = Eigen::Vector3d(xy(rng), xy(rng), 1.0) * 3.0;  // not unit
  std::vector<std::optional<RayHit>> hits(dirs.size());
  caster.FirstHits(origin, dirs, hits);
  int hit_near = 0, hit_far = 0, missed = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto alone = caster.FirstHit(origin, dirs[i]);
    ASSERT_EQ(alone.has_value(), hits[i].has_value()) << i;
    if (!alone) {
      ++missed;
      continue;
    }
    EXPECT_EQ(hits[i]->element, alone->element) << i;
    EXPECT_EQ(hits[i]->triangle, alone->triangle) << i;
    EXPECT_EQ(hits[i]->distance, alone->distance) << i;
    EXPECT_EQ(hits[i]->point, alone->point) << i;
    EXPECT_EQ(hits[i]->normal, alone->normal) << i;
    (alone->element == 1 ? hit_near : hit_far) += 1;
  }
  // The cone covers both quads and the sky around them.
  std::printf("stream of %zu rays: near %d, far %d, missed %d\n", dirs.size(), hit_near, hit_far,
              missed);
  EXPECT_GT(hit_near, 100);
  EXPECT_GT(hit_far, 100);
  EXPECT_GT(missed, 100);
}

TEST(RayCaster, AStreamNeedsOneSlotPerRayAndNoZeroDirection) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  std::vector<Eigen::Vector3d> dirs = {{0, 0, 1}, {0, 0, 0}};
  std::vector<std::optional<RayHit>> hits(1);
  EXPECT_THROW(caster.FirstHits({0, 0, 0}, dirs, hits), std::logic_error);
  hits.resize(2);
  EXPECT_THROW(caster.FirstHits({0, 0, 0}, dirs, hits), std::logic_error);
  dirs.clear();
  hits.clear();
  caster.FirstHits({0, 0, 0}, dirs, hits);  // an empty stream is fine
}

TEST(RayCaster, ZeroDirectionIsAProgrammerError) {
  const CadModel m = TwoQuads();
  const RayCaster caster(m);
  EXPECT_THROW(caster.FirstHit({0, 0, 0}, {0, 0, 0}), std::logic_error);
  EXPECT_THROW(caster.Occluded({0, 0, 0}, {0, 0, 0}, 0, 1), std::logic_error);
}

}  // namespace
}  // namespace plumbline

namespace plumbline {
namespace {

// A unit cube element and a far quad: closest points are known in closed form.
CadModel CubeAndQuad() {
  CadModel m;
  CadElement cube;
  cube.name = "cube";
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) {
    cube.triangles.emplace_back(f[0], f[1], f[2]);
    cube.triangles.emplace_back(f[0], f[2], f[3]);
  }
  for (const auto& v : cube.vertices) cube.bbox.extend(v);
  CadElement quad;
  quad.name = "quad";
  quad.vertices = {{10, 0, 0}, {12, 0, 0}, {12, 2, 0}, {10, 2, 0}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& v : quad.vertices) quad.bbox.extend(v);
  m.elements = {cube, quad};
  return m;
}

TEST(RayCasterClosest, FaceEdgeAndVertexRegions) {
  const CadModel m = CubeAndQuad();
  const RayCaster caster(m);
  // Above the top face: straight down onto it.
  auto c = caster.Closest({0.3, 0.6, 1.7}, 10);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->element, 0);
  EXPECT_LT((c->point - Eigen::Vector3d(0.3, 0.6, 1.0)).norm(), 1e-12);
  EXPECT_NEAR(c->distance, 0.7, 1e-12);
  EXPECT_NEAR(std::abs(c->normal.z()), 1.0, 1e-12);
  // Off an edge and off a vertex.
  c = caster.Closest({-1, 0.5, -1}, 10);
  ASSERT_TRUE(c);
  EXPECT_LT((c->point - Eigen::Vector3d(0, 0.5, 0)).norm(), 1e-12);
  EXPECT_NEAR(c->distance, std::sqrt(2.0), 1e-12);
  c = caster.Closest({2, 2, 2}, 10);
  ASSERT_TRUE(c);
  EXPECT_LT((c->point - Eigen::Vector3d(1, 1, 1)).norm(), 1e-12);
  // Nearer the quad: the quad wins.
  c = caster.Closest({11, 1, 0.25}, 10);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->element, 1);
  EXPECT_NEAR(c->distance, 0.25, 1e-12);
}

TEST(RayCasterClosest, RadiusLimitsTheSearch) {
  const CadModel m = CubeAndQuad();
  const RayCaster caster(m);
  EXPECT_FALSE(caster.Closest({5, 0.5, 0.5}, 3.9));
  auto c = caster.Closest({5, 0.5, 0.5}, 4.1);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->distance, 4.0, 1e-12);
  EXPECT_FALSE(caster.Closest({0.5, 0.5, 0.5}, 0));
}

TEST(RayCasterClosest, MatchesBruteForceOnRandomQueries) {
  const CadModel m = CubeAndQuad();
  const RayCaster caster(m);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 14);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng) * 0.3, u(rng) * 0.3);
    // Brute force over the cube's and quad's faces via dense sampling is too coarse; use the
    // closed forms: distance to the axis-aligned unit box, and to the quad rectangle.
    const Eigen::Vector3d box_clamped =
        p.cwiseMax(Eigen::Vector3d::Zero()).cwiseMin(Eigen::Vector3d::Ones());
    double d_box = (p - box_clamped).norm();
    if (d_box == 0) {  // inside: distance to the nearest face
      d_box = std::min({p.x(), 1 - p.x(), p.y(), 1 - p.y(), p.z(), 1 - p.z()});
    }
    const Eigen::Vector3d q_clamped(std::clamp(p.x(), 10.0, 12.0), std::clamp(p.y(), 0.0, 2.0),
                                    0.0);
    const double d_quad = (p - q_clamped).norm();
    const auto c = caster.Closest(p, 100);
    ASSERT_TRUE(c);
    EXPECT_NEAR(c->distance, std::min(d_box, d_quad), 1e-9) << p.transpose();
  }
}

}  // namespace
}  // namespace plumbline
