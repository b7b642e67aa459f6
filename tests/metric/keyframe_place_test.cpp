// A split reconstruction on the tiny site (issue 12 items 4 and 6): the map cut into two parts
// that share no point, the second moved into a frame of its own (another rotation, scale and
// origin, as a second COLMAP model has). The clicks register the first part only; the check
// excludes the second; clicks of its own in one of its keyframes place it (PlaceByClicks) next to
// the truth, and queries then use it.
#include "plumbline/metric/keyframe_place.hpp"

#include <gtest/gtest.h>

#include <set>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/eval/site_truth.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/slam/map_parts.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline {
namespace {

struct SplitSite {
  Site site;
  SlamMap map;
  CadModel cad;
  std::set<std::int64_t> second;  // the second part's keyframe ids
};

// The site's map, its last half of the keyframes cut off into a part of its own frame.
SplitSite MakeSplitSite() {
  SplitSite s;
  auto site = LoadSite(TINY_SITE);
  EXPECT_TRUE(site.ok()) << site.error().message;
  s.site = *site;
  auto map = ReadColmapText(site->map_colmap);
  auto cad = LoadCadModel(site->cad_model);
  EXPECT_TRUE(map.ok() && cad.ok());
  s.map = *map;
  s.cad = *cad;
  const std::size_t n = s.map.keyframes.size();
  for (std::size_t k = n / 2; k < n; ++k) s.second.insert(s.map.keyframes[k].id);
  // Another frame: turned, scaled and moved.
  const Sim3d other_from_map(
      0.6, Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.3, 1, -0.2).normalized())),
      Eigen::Vector3d(4, -2, 7));
  for (Keyframe& k : s.map.keyframes)
    if (s.second.count(k.id)) k.cam_from_world = TransformPose(k.cam_from_world, other_from_map);
  std::vector<MapPoint> points;
  for (MapPoint p : s.map.points) {
    std::vector<Observation> first, second;
    for (const Observation& ob : p.observations)
      (s.second.count(ob.keyframe_id) ? second : first).push_back(ob);
    // A point both halves saw becomes two, one per model, as two reconstructions triangulate it
    // twice.
    if (!first.empty()) {
      MapPoint a = p;
      a.observations = first;
      a.reference_keyframe = first.front().keyframe_id;
      points.push_back(a);
    }
    if (!second.empty()) {
      MapPoint b = p;
      b.id += 1000000;
      b.position = other_from_map * p.position;
      b.observations = second;
      b.reference_keyframe = second.front().keyframe_id;
      points.push_back(b);
    }
  }
  s.map.points = points;
  return s;
}

ProjectData RegisterAndCheck(const SplitSite& s, RegistrationReport* report) {
  const RayCaster scene(s.cad);
  RegistrationInput in{&s.map, &scene, s.site.images_dir, *ReadClicksJson(s.site.ground_truth)};
  *report = RegisterMap(in);
  EXPECT_TRUE(report->success) << report->message;
  ProjectData p = MakeRegisteredProject(s.map, RecordOfRegistration(*report), s.site.dir.string(),
                                        s.site.cad_model.string(), s.site.images_dir.string());
  auto db = SpatialDatabase::FromData(p, s.cad);
  EXPECT_TRUE(db.ok());
  KeyframeCheckOptions check;
  check.trusted_keyframes = {report->keyframe0, report->keyframe1};
  const KeyframeCheckReport r = CheckKeyframes(**db, check);
  EXPECT_TRUE(r.error.empty()) << r.error;
  p.keyframe_checks = r.keyframes;
  return p;
}

TEST(KeyframePlace, TheClicksRegisterTheirPartAndTheOtherPartIsExcluded) {
  const SplitSite s = MakeSplitSite();
  ASSERT_EQ(PartCount(KeyframeParts(s.map)), 2);
  RegistrationReport report;
  const ProjectData p = RegisterAndCheck(s, &report);
  EXPECT_EQ(report.map_parts, 2);
  EXPECT_EQ(report.part_keyframes, static_cast<int>(s.map.keyframes.size() - s.second.size()));
  // The registered part is where the truth is (the other part's points did not pull the
  // refinement).
  bool all_found = false;
  const std::vector<Rigid3d> truth = TrueCamFromCadByImage(s.site, p.map, &all_found);
  ASSERT_TRUE(all_found);
  for (std::size_t k = 0; k < p.map.keyframes.size(); ++k) {
    const KeyframeCheck& c = p.keyframe_checks[k];
    if (s.second.count(c.keyframe_id)) {
      EXPECT_EQ(c.state, "excluded");
      EXPECT_NE(c.reason.find("another part of the map"), std::string::npos) << c.reason;
    } else {
      EXPECT_NE(c.state, "excluded") << c.reason;
      EXPECT_LT((p.keyframe_cam_from_cad[k].Center() - truth[k].Center()).norm(), 0.03)
          << "keyframe " << c.keyframe_id;
    }
  }
  // Re-localisation either leaves the part excluded or puts it where the truth is; never elsewhere.
  ProjectData checked = p;
  KeyframeCheckOptions check;
  check.trusted_keyframes = {report.keyframe0, report.keyframe1};
  const ModelCheckReport m = CheckAgainstModel(checked, s.cad, check);
  ASSERT_TRUE(m.error.empty()) << m.error;
  for (std::size_t k = 0; k < checked.map.keyframes.size(); ++k)
    if (checked.keyframe_checks[k].state == "relocalised")
      EXPECT_LT((checked.keyframe_cam_from_cad[k].Center() - truth[k].Center()).norm(), 0.15)
          << checked.keyframe_checks[k].reason;
}

TEST(KeyframePlace, ClicksOfItsOwnPlaceTheOtherPartNextToTheTruth) {
  const SplitSite s = MakeSplitSite();
  RegistrationReport report;
  ProjectData p = RegisterAndCheck(s, &report);
  const RayCaster scene(s.cad);
  // Clicks in one keyframe of the second part, as the engineer would make them.
  const std::size_t n = p.map.keyframes.size();
  const Keyframe& clicked = p.map.keyframes[n / 2 + 3];
  auto truth_clicks = ClicksFromTruth(s.site, clicked.image, 7);
  ASSERT_TRUE(truth_clicks.ok()) << truth_clicks.error().message;
  RegistrationClicks clicks;
  clicks.image = clicked.image;
  clicks.cad_points = truth_clicks->cad_points;
  clicks.pixels = truth_clicks->pixels;

  // Clicks in a keyframe that is not excluded are refused, and change nothing.
  RegistrationClicks wrong = clicks;
  wrong.image = p.map.keyframes[2].image;
  const ProjectData before = p;
  const PlaceReport refused = PlaceByClicks(p, s.cad, scene, wrong);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("is not excluded"), std::string::npos) << refused.message;
  EXPECT_EQ(p.keyframe_checks[2].state, before.keyframe_checks[2].state);

  const PlaceReport r = PlaceByClicks(p, s.cad, scene, clicks);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.keyframes.size(), s.second.size());
  EXPECT_GT(r.points_moved, 100);
  bool all_found = false;
  const std::vector<Rigid3d> truth = TrueCamFromCadByImage(s.site, p.map, &all_found);
  ASSERT_TRUE(all_found);
  double worst_centre = 0, worst_angle = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!s.second.count(p.map.keyframes[k].id)) continue;
    EXPECT_EQ(p.keyframe_checks[k].state, "relocalised") << p.keyframe_checks[k].reason;
    worst_centre =
        std::max(worst_centre, (p.keyframe_cam_from_cad[k].Center() - truth[k].Center()).norm());
    worst_angle = std::max(
        worst_angle, RotationAngleDeg(p.keyframe_cam_from_cad[k].rotation, truth[k].rotation));
  }
  std::printf(
      "second part placed by its own clicks: worst centre %.1f cm, worst rotation %.3f deg\n",
      100 * worst_centre, worst_angle);
  EXPECT_LT(worst_centre, 0.05);
  EXPECT_LT(worst_angle, 0.3);
  EXPECT_EQ(r.counts.at("excluded"), 0);
  // Its keyframes are back in the ranked views.
  auto db = SpatialDatabase::FromData(p, s.cad);
  ASSERT_TRUE(db.ok());
  QueryOptions all;
  all.top_k = -1;
  int second_views = 0;
  for (std::size_t e = 0; e < s.cad.elements.size(); ++e)
    if (s.cad.elements[e].type == "IfcWindow")
      for (const RankedView& v : RankViews(**db, static_cast<int>(e), all))
        second_views += s.second.count(v.keyframe) > 0;
  EXPECT_GT(second_views, 0);
  // Placed once, the part is no longer excluded: clicking it again is refused.
  EXPECT_FALSE(PlaceByClicks(p, s.cad, scene, clicks).success);
}

}  // namespace
}  // namespace plumbline
