// Keyframes checked against the model (issue 12 item 6) on the tiny site: with the registered
// poses every keyframe agrees; keyframes moved where a glued facade would put them (turned 90
// degrees about the vertical through the building, as COLMAP's map of a repetitive facade can)
// are excluded, and no query then returns them.
#include "plumbline/metric/keyframe_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include <unistd.h>

#include "../common/damaged_images.hpp"
#include "../common/registered_site.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline {
namespace {

TEST(KeyframeCheck, EveryRegisteredKeyframeOfTheTinySiteAgrees) {
  auto s = testing::RegisterSite(TINY_SITE);
  const KeyframeCheckReport r = CheckKeyframes(*s->db);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.keyframes.size(), s->db->project().map.keyframes.size());
  EXPECT_EQ(r.excluded, 0);
  EXPECT_EQ(r.agrees + r.undecided, static_cast<int>(r.keyframes.size()));
  EXPECT_GE(r.agrees, static_cast<int>(r.keyframes.size()) - 2);
  for (const KeyframeCheck& c : r.keyframes) {
    EXPECT_LE(c.windows_agreeing, c.windows_expected);
    EXPECT_LE(c.points_on_model, c.points);
    if (c.state == "agrees" && c.windows_expected >= 2)
      EXPECT_GE(c.windows_agreeing * 2, c.windows_expected) << c.reason;
  }
}

TEST(KeyframeCheck, KeyframesOfAGluedFacadeAreExcludedAndLeaveTheQueries) {
  auto s = testing::RegisterSite(TINY_SITE);
  ProjectData p = s->db->project();
  const CadModel cad = s->db->cad();
  // Turn the last four keyframes (and nothing else) 90 degrees about the vertical through the
  // model's centre: their images still show the south facade, their poses now face a side wall.
  const Eigen::Vector3d centre = cad.Bounds().center();
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(M_PI / 2, cad.up_axis.normalized()));
  const Sim3d moved(1.0, turn, centre - turn * centre);
  std::set<std::int64_t> glued;
  const std::size_t n = p.map.keyframes.size();
  for (std::size_t k = n - 4; k < n; ++k) {
    p.keyframe_cam_from_cad[k] = TransformPose(p.keyframe_cam_from_cad[k], moved);
    glued.insert(p.map.keyframes[k].id);
  }
  // The glued keyframes and the points only they see are one SfM component and move together;
  // what they shared with the rest was the glue, and goes.
  for (std::size_t i = 0; i < p.map.points.size(); ++i) {
    auto& obs = p.map.points[i].observations;
    bool only_glued = !obs.empty();
    for (const Observation& o : obs) only_glued &= glued.count(o.keyframe_id) > 0;
    if (only_glued) {
      p.point_in_cad[i] = moved * p.point_in_cad[i];
    } else {
      std::erase_if(obs, [&](const Observation& o) { return glued.count(o.keyframe_id) > 0; });
    }
  }
  auto db = SpatialDatabase::FromData(p, cad);
  ASSERT_TRUE(db.ok()) << db.error().message;
  KeyframeCheckOptions options;
  options.trusted_keyframes = {p.map.keyframes[0].id,
                               p.map.keyframes[1].id};  // as register trusts its clicks
  const KeyframeCheckReport r = CheckKeyframes(**db, options);
  ASSERT_TRUE(r.error.empty()) << r.error;
  for (std::size_t k = 0; k < n; ++k) {
    const bool is_glued = glued.count(r.keyframes[k].keyframe_id) > 0;
    EXPECT_EQ(r.keyframes[k].state == "excluded", is_glued)
        << "keyframe " << r.keyframes[k].keyframe_id << ": " << r.keyframes[k].state << ", "
        << r.keyframes[k].reason;
  }
  // Kept in the project, the verdicts take the glued keyframes out of every ranked view.
  p.keyframe_checks = r.keyframes;
  auto checked = SpatialDatabase::FromData(p, cad);
  ASSERT_TRUE(checked.ok()) << checked.error().message;
  int views = 0;
  for (std::size_t e = 0; e < cad.elements.size(); ++e) {
    if (cad.elements[e].type != "IfcWindow") continue;
    QueryOptions all;
    all.top_k = -1;
    for (const RankedView& v : RankViews(**checked, static_cast<int>(e), all)) {
      EXPECT_EQ(glued.count(v.keyframe), 0u)
          << cad.elements[e].name << " ranked excluded keyframe " << v.keyframe;
      ++views;
    }
  }
  EXPECT_GT(views, 0);

  // Re-localised by their windows: the four move back where the registration had them (within 10
  // cm), confirmed by the keyframes that see the same wall.
  const ProjectData before = s->db->project();
  ProjectData fixed = p;
  RelocaliseOptions relocalise;
  relocalise.check = options;
  const RelocaliseReport relocalised = RelocaliseExcludedRuns(**db, r, fixed, relocalise);
  ASSERT_TRUE(relocalised.error.empty()) << relocalised.error;
  ASSERT_EQ(relocalised.runs.size(), 1u);
  EXPECT_TRUE(relocalised.runs[0].relocalised)
      << relocalised.runs[0].reason << " (" << relocalised.runs[0].hypotheses << " hypotheses)";
  EXPECT_EQ(relocalised.keyframes_relocalised, 4);
  for (std::size_t k = n - 4; k < n; ++k) {
    EXPECT_EQ(fixed.keyframe_checks[k].state, "relocalised") << fixed.keyframe_checks[k].reason;
    EXPECT_LT(
        (fixed.keyframe_cam_from_cad[k].Center() - before.keyframe_cam_from_cad[k].Center()).norm(),
        0.10)
        << "keyframe " << p.map.keyframes[k].id;
    // From window centres alone (as-built sizes differ from the design): measured 0.52 degrees.
    EXPECT_LT(RotationAngleDeg(fixed.keyframe_cam_from_cad[k].rotation,
                               before.keyframe_cam_from_cad[k].rotation),
              1.0);
  }
}

TEST(KeyframeCheck, AKeyframeWhoseImageIsTruncatedIsJudgedByItsPointsAndTheOthersAsBefore) {
  auto s = testing::RegisterSite(TINY_SITE);
  const KeyframeCheckReport intact = CheckKeyframes(*s->db);
  ASSERT_TRUE(intact.error.empty()) << intact.error;
  // The first keyframe whose window test decided: its image is read.
  std::size_t k = 0;
  while (k < intact.keyframes.size() && intact.keyframes[k].windows_expected < 2) ++k;
  ASSERT_LT(k, intact.keyframes.size());
  ASSERT_GT(intact.keyframes[k].windows_agreeing, 0);
  const auto copy = test::WithDamagedImage(*s->db, k);
  const KeyframeCheckReport r = CheckKeyframes(*copy->db);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.unreadable_images, 1);
  ASSERT_EQ(r.keyframes.size(), intact.keyframes.size());
  for (std::size_t j = 0; j < r.keyframes.size(); ++j) {
    const KeyframeCheck &c = r.keyframes[j], &b = intact.keyframes[j];
    if (j != k) {
      EXPECT_EQ(c.state, b.state) << j;
      EXPECT_EQ(c.reason, b.reason) << j;
      EXPECT_EQ(c.windows_agreeing, b.windows_agreeing) << j;
      continue;
    }
    // Its windows are not seen in an image, its points still lie on the model: it agrees by them.
    EXPECT_EQ(c.windows_agreeing, 0);
    EXPECT_EQ(c.points, b.points);
    EXPECT_EQ(c.state, "agrees");
    EXPECT_EQ(c.reason.rfind("its image could not be read (" + copy->damaged.string() +
                                 ": truncated JPEG (no end-of-image marker)); ",
                             0),
              0u)
        << c.reason;
    EXPECT_NE(c.reason.find(" of its " + std::to_string(b.points) + " map points on the model"),
              std::string::npos)
        << c.reason;
  }
  EXPECT_EQ(r.agrees, intact.agrees);
  EXPECT_EQ(r.excluded, 0);
}

TEST(KeyframeCheck, NoReadableImageFailsTheCheck) {
  auto s = testing::RegisterSite(TINY_SITE);
  ProjectData p = s->db->project();
  p.images_dir = (std::filesystem::temp_directory_path() / "plumbline-no-such-images").string();
  auto db = SpatialDatabase::FromData(std::move(p), s->db->cad());
  ASSERT_TRUE(db.ok()) << db.error().message;
  const KeyframeCheckReport r = CheckKeyframes(**db);
  EXPECT_TRUE(r.keyframes.empty());
  EXPECT_NE(r.error.find("plumbline-no-such-images/kf_"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find(": file not found"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace plumbline
