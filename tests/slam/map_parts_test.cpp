// Parts of a map and maps put together (slam/map_parts.hpp), on the synthetic map of the slam
// tests: one part as written; cut in two when the points linking the halves go; put back together
// from two maps with renumbered points and cameras.
#include "plumbline/slam/map_parts.hpp"

#include <gtest/gtest.h>

#include <set>

#include "slam_test_util.hpp"

namespace plumbline {
namespace {

// The map with every point that links keyframes of both halves (first three / last three) removed.
SlamMap CutInHalves(const SlamMap& map) {
  std::set<std::int64_t> first;
  for (std::size_t k = 0; k < 3; ++k) first.insert(map.keyframes[k].id);
  SlamMap out = map;
  std::erase_if(out.points, [&](const MapPoint& p) {
    bool a = false, b = false;
    for (const Observation& ob : p.observations) (first.count(ob.keyframe_id) ? a : b) = true;
    return a && b;
  });
  return out;
}

TEST(MapParts, AConnectedMapIsOnePart) {
  const SlamMap map = test::MakeSyntheticMap();
  const std::vector<int> parts = KeyframeParts(map);
  ASSERT_EQ(parts.size(), map.keyframes.size());
  EXPECT_EQ(PartCount(parts), 1);
}

TEST(MapParts, TwoHalvesWithoutSharedPointsAreTwoPartsAndSubMapKeepsOwnPoints) {
  const SlamMap cut = CutInHalves(test::MakeSyntheticMap());
  // No part holds keyframes of both halves (a half may be several parts: its keyframes look
  // different ways and need not share points among themselves).
  const std::vector<int> parts = KeyframeParts(cut);
  EXPECT_GE(PartCount(parts), 2);
  for (int a = 0; a < 3; ++a)
    for (int b = 3; b < 6; ++b) EXPECT_NE(parts[a], parts[b]);
  EXPECT_EQ(KeyframeParts(test::MakeSyntheticMap()), std::vector<int>(6, 0));
  const SlamMap second = SubMap(cut, {false, false, false, true, true, true});
  ASSERT_EQ(second.keyframes.size(), 3u);
  EXPECT_EQ(second.keyframes[0].id, cut.keyframes[3].id);
  EXPECT_EQ(second.cameras.size(), cut.cameras.size());
  EXPECT_GT(second.points.size(), 0u);
  std::set<std::int64_t> ids;
  for (const Keyframe& k : second.keyframes) ids.insert(k.id);
  for (const MapPoint& p : second.points)
    for (const Observation& ob : p.observations)
      EXPECT_TRUE(ids.count(ob.keyframe_id)) << "point " << p.id;
  // A point seen by a left-out keyframe is left out: the uncut map's halves share points.
  const SlamMap whole = test::MakeSyntheticMap();
  EXPECT_LT(SubMap(whole, {false, false, false, true, true, true}).points.size() +
                SubMap(whole, {true, true, true, false, false, false}).points.size(),
            whole.points.size());
}

TEST(MapParts, MergeRenumbersPointsAndCamerasCalibratedTwice) {
  const SlamMap cut = CutInHalves(test::MakeSyntheticMap());
  SlamMap a = SubMap(cut, {true, true, true, false, false, false});
  SlamMap b = SubMap(cut, {false, false, false, true, true, true});
  // COLMAP numbers each model's points from 1 and refines each model's camera on its own.
  for (SlamMap* m : {&a, &b})
    for (std::size_t i = 0; i < m->points.size(); ++i)
      m->points[i].id = static_cast<std::int64_t>(i) + 1;
  b.cameras[0].fx += 2.5;
  auto merged = MergeMaps({a, b});
  ASSERT_TRUE(merged.ok()) << merged.error().message;
  EXPECT_EQ(merged->keyframes.size(), 6u);
  EXPECT_EQ(merged->points.size(), a.points.size() + b.points.size());
  std::set<std::int64_t> point_ids;
  for (const MapPoint& p : merged->points) point_ids.insert(p.id);
  EXPECT_EQ(point_ids.size(), merged->points.size());
  // Camera 1 twice with different focal lengths: the second model's is a new camera, and its
  // keyframes use it.
  EXPECT_EQ(merged->cameras.size(), a.cameras.size() + 1);
  for (const Keyframe& k : merged->keyframes) {
    const Camera* cam = merged->FindCamera(k.camera_id);
    ASSERT_NE(cam, nullptr);
    const bool from_b = std::any_of(b.keyframes.begin(), b.keyframes.end(),
                                    [&](const Keyframe& x) { return x.id == k.id; });
    const Keyframe& original = *(from_b ? b : a).FindKeyframe(k.id);
    EXPECT_EQ(cam->fx, (from_b ? b : a).FindCamera(original.camera_id)->fx);
  }
  EXPECT_EQ(PartCount(KeyframeParts(*merged)),
            PartCount(KeyframeParts(a)) + PartCount(KeyframeParts(b)));
  // One image in two models is refused.
  auto twice = MergeMaps({a, a});
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message.find("is in an earlier map too"), std::string::npos)
      << twice.error().message;
}

}  // namespace
}  // namespace plumbline
