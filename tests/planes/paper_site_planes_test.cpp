// Facade planes of the paper site (issue 4: "on the paper site every facade plane is found with
// normal error < 1 degree and offset < 2 cm"). The site takes minutes to generate, so the test runs
// only when PLUMBLINE_PAPER_SITE names a generated site folder:
//   build/src/cli/plumbline synth --preset paper --out /tmp/paper
//   PLUMBLINE_PAPER_SITE=/tmp/paper build-planes/tests/planes/paper_site_planes_test
// The map points are moved into the CAD frame with the site's TRUE cad_from_map, so that the
// figures measure plane fitting alone, not registration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "plane_cloud.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/planes/plane_fit.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/synth/building.hpp"

namespace plumbline {
namespace {

// Map noise is 0.2% of the depth (1.2-2.4 cm at the 6-12 m standoffs, isotropic): a 5 cm
// threshold keeps about 95% of a wall's points at 12 m and still stays clear of the glass
// (12 cm behind the wall face) and the column faces (25 cm in front).
PlaneFitOptions SiteOptions() {
  PlaneFitOptions o;
  o.distance_threshold_m = 0.05;
  o.min_inliers = 100;
  o.cluster_tolerance_m = 0.5;
  o.seed = 1;
  return o;
}

TEST(PaperSitePlanes, EveryObservedFacadeIsFoundWithinOneDegreeAndTwoCentimetres) {
  const char* dir = std::getenv("PLUMBLINE_PAPER_SITE");
  if (dir == nullptr || *dir == 0)
    GTEST_SKIP() << "set PLUMBLINE_PAPER_SITE to a paper site folder";
  const Result<Site> site = LoadSite(dir);
  ASSERT_TRUE(site.ok()) << site.error().message;
  const Result<SlamMap> map = ReadColmapText(site->map_colmap);
  ASSERT_TRUE(map.ok()) << map.error().message;
  std::vector<Eigen::Vector3d> p_in_cad;
  for (const MapPoint& p : map->points) p_in_cad.push_back(site->cad_from_map * p.position);

  const PlaneFitOptions options = SiteOptions();
  const PlaneFitReport r = FitPlanes(p_in_cad, options);
  std::printf("%zu map points: %s, %.3f s\n", p_in_cad.size(), r.message.c_str(), r.seconds);

  const SiteConfig& c = site->config;
  const std::vector<Facade> facades = synth_detail::MakeFacades(
      0, c.bays * c.bay_width_m, -c.bays_side * c.bay_width_m, 0, 0, c.storeys * c.storey_height_m);
  int checked = 0;
  for (const Facade& f : facades) {
    const double d = -f.normal.dot(f.origin);
    // Points the drone saw on this wall face (within 5 cm of it, inside its outline).
    int on_face = 0;
    for (const Eigen::Vector3d& p : p_in_cad) {
      const Eigen::Vector3d q = p - f.origin;
      const double s = q.dot(f.right);
      if (std::abs(f.normal.dot(p) + d) < 0.05 && s > 0 && s < f.length_m && q.y() > 0 &&
          q.y() < f.height_m)
        ++on_face;
    }
    // The facade's plane: the largest fitted plane within 5 degrees and 10 cm of it.
    int best = -1;
    for (std::size_t j = 0; j < r.planes.size() && best < 0; ++j) {
      const Plane& p = r.planes[j];
      if (test::NormalErrorDeg(p.normal, f.normal) < 5 &&
          test::OffsetError(p.normal, p.offset, f.normal, d) < 0.1)
        best = static_cast<int>(j);  // planes come largest first
    }
    if (on_face < options.min_inliers) {
      std::printf("%-6s facade: %d map points on its face, not observed (not checked)\n",
                  f.name.c_str(), on_face);
      continue;
    }
    ++checked;
    SCOPED_TRACE(f.name);
    ASSERT_GE(best, 0) << "no fitted plane near the " << f.name << " facade";
    const Plane& p = r.planes[best];
    const double deg = test::NormalErrorDeg(p.normal, f.normal);
    const double m = test::OffsetError(p.normal, p.offset, f.normal, d);
    // How far the fitted plane strays from the wall face anywhere over the facade's outline.
    double stray = 0;
    for (const double s : {0.0, f.length_m})
      for (const double h : {0.0, f.height_m})
        stray = std::max(
            stray, std::abs(p.normal.dot(f.origin + s * f.right + h * Eigen::Vector3d::UnitY()) +
                            p.offset));
    std::printf(
        "%-6s facade: %d map points on its face; fitted plane of %zu points: normal error "
        "%.4f deg, offset error %.2f mm, at most %.2f mm from the face over the facade, rms "
        "%.1f mm\n",
        f.name.c_str(), on_face, p.inliers.size(), deg, m * 1000, stray * 1000, p.rms_m * 1000);
    EXPECT_LT(deg, 1.0);
    EXPECT_LT(m, 0.02);
  }
  EXPECT_GE(checked, 2) << "the paper site's drone films the south and east facades";
}

}  // namespace
}  // namespace plumbline
