// Click-to-query on a registered site: the tiny site in CI; the paper site for docs/spatial.md when
// PLUMBLINE_PAPER_SITE names one (the acceptance figure of issue 4, item "Done when" 1).
#include "plumbline/spatial/query.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <optional>

#include "../common/registered_site.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/synth/building.hpp"

namespace plumbline {
namespace {

using Registered = testing::RegisteredSite;
using testing::RegisterSite;

// Ground truth: does keyframe k show the as-built window whole and unoccluded?
bool ShowsWhole(const Registered& s, const SiteWindowTruth& w, size_t k) {
  const Camera& cam = s.site.camera;
  const Rigid3d& pose = s.site.keyframes[k].cam_from_cad;
  const Eigen::Vector3d eye = pose.Center();
  for (const auto& c : w.asbuilt_corners) {
    const auto px = cam.Project(pose * c);
    if (!px || !cam.IsInside(*px)) return false;
    if (s.asbuilt_scene->Occluded(eye, c - eye, 0, (c - eye).norm() - 0.02)) return false;
  }
  return true;
}

struct Share {
  int windows_seen_whole = 0, top_view_whole = 0, source_keyframe_whole = 0;
};

Share Evaluate(const Registered& s) {
  Share share;
  for (const auto& w : s.site.windows) {
    bool any = false;
    for (size_t k = 0; k < s.site.keyframes.size() && !any; ++k) any = ShowsWhole(s, w, k);
    if (!any) continue;
    ++share.windows_seen_whole;
    const QueryResult q = QueryElement(*s.db, w.element);
    EXPECT_TRUE(q.ok) << q.error;
    if (!q.ok || q.views.empty()) continue;
    // Keyframe ids to indices into the site's keyframes (ids need not equal positions).
    auto index_of = [&](std::int64_t id) -> std::optional<size_t> {
      for (size_t k = 0; k < s.site.keyframes.size(); ++k)
        if (s.site.keyframes[k].id == id) return k;
      return std::nullopt;
    };
    const auto top = index_of(q.views[0].keyframe), source = index_of(q.source_keyframe);
    share.top_view_whole += top && ShowsWhole(s, w, *top);
    share.source_keyframe_whole += source && ShowsWhole(s, w, *source);
  }
  return share;
}

const Registered& Tiny() {
  static std::unique_ptr<Registered> t = RegisterSite(TINY_SITE);
  return *t;
}

TEST(Query, TopRankedViewShowsEveryWindowWhole) {
  const Share share = Evaluate(Tiny());
  std::printf(
      "tiny site: %d windows seen whole by some keyframe; top-ranked view shows %d whole, "
      "the paper's source keyframe %d\n",
      share.windows_seen_whole, share.top_view_whole, share.source_keyframe_whole);
  EXPECT_GE(share.windows_seen_whole, 4);  // the south facade's four (only it is flown)
  EXPECT_EQ(share.top_view_whole, share.windows_seen_whole);
}

TEST(Query, PaperSiteAcceptance) {
  const char* dir = std::getenv("PLUMBLINE_PAPER_SITE");
  if (!dir) GTEST_SKIP() << "set PLUMBLINE_PAPER_SITE to a generated paper site to measure";
  const auto s = RegisterSite(dir);
  const Share share = Evaluate(*s);
  std::printf(
      "paper site: %d windows seen whole by some keyframe; top-ranked view shows %d whole (%.1f "
      "%%), "
      "the paper's source keyframe %d (%.1f %%)\n",
      share.windows_seen_whole, share.top_view_whole,
      100.0 * share.top_view_whole / share.windows_seen_whole, share.source_keyframe_whole,
      100.0 * share.source_keyframe_whole / share.windows_seen_whole);
  EXPECT_EQ(share.top_view_whole, share.windows_seen_whole);
}

TEST(Query, RayThroughAWindowFindsItAndSnapsToAVertex) {
  const Registered& s = Tiny();
  const auto& w = s.site.windows[0];
  const Eigen::Vector3d centre = 0.25 * (w.design_corners[0] + w.design_corners[1] +
                                         w.design_corners[2] + w.design_corners[3]);
  const Eigen::Vector3d eye = centre + Eigen::Vector3d(0.5, 0.3, 8.0);
  const QueryResult q = QueryRay(*s.db, eye, centre - eye);
  ASSERT_TRUE(q.ok) << q.error;
  EXPECT_EQ(q.element_name, w.element);
  EXPECT_EQ(q.element_type, "IfcWindow");
  EXPECT_EQ(q.element_guid.size(), 22u);
  // The snapped vertex is one of the element's vertices and the nearest to the hit.
  const CadElement& e = s.db->cad().elements[q.element];
  double best = 1e300;
  for (const auto& v : e.vertices) best = std::min(best, (v - q.hit.point).norm());
  EXPECT_NEAR((q.snapped_vertex - q.hit.point).norm(), best, 1e-12);
  EXPECT_GE(q.source_keyframe, 0);
  EXPECT_LT(q.nearest_point_distance_m, 0.5);
  ASSERT_FALSE(q.views.empty());
  EXPECT_TRUE(q.views[0].whole);
  for (size_t i = 1; i < q.views.size(); ++i)
    EXPECT_TRUE(
        q.views[i - 1].whole > q.views[i].whole ||
        (q.views[i - 1].whole == q.views[i].whole && q.views[i - 1].score >= q.views[i].score));
  // By GlobalId too.
  const QueryResult by_guid = QueryElement(*s.db, q.element_guid);
  ASSERT_TRUE(by_guid.ok);
  EXPECT_EQ(by_guid.element_name, w.element);
}

TEST(Query, ErrorsAreClear) {
  const Registered& s = Tiny();
  QueryResult q = QueryRay(*s.db, {0, 50, 0}, {0, 1, 0});
  EXPECT_FALSE(q.ok);
  EXPECT_NE(q.error.find("misses"), std::string::npos);
  q = QueryRay(*s.db, {0, 0, 0}, {0, 0, 0});
  EXPECT_FALSE(q.ok);
  q = QueryElement(*s.db, "IfcWindow_no_such");
  EXPECT_FALSE(q.ok);
  EXPECT_NE(q.error.find("no element"), std::string::npos);
  q = QueryPoint(*s.db, {500, 500, 500});
  EXPECT_FALSE(q.ok);
  ProjectData empty;
  empty.registered = true;
  auto db = SpatialDatabase::FromData(empty, CadModel{});
  EXPECT_FALSE(db.ok());
  ProjectData unregistered;
  db = SpatialDatabase::FromData(unregistered, CadModel{});
  ASSERT_FALSE(db.ok());
  EXPECT_NE(db.error().message.find("not registered"), std::string::npos);
}

}  // namespace
}  // namespace plumbline
