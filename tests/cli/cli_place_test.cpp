// A split reconstruction end to end through the real `plumbline` (issue 12 items 4 and 6): the
// tiny site's keyframes as two COLMAP models in a `plumbline map` folder (the second in a frame of
// its own, its points triangulated again), `new` keeps both, `register` registers the clicked one
// and excludes the other, `place` with clicks of its own (`eval clicks`, from the truth) puts it
// next to the truth, and `inspect` then measures every window on views that truly show it.
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "plumbline/slam/map_io.hpp"

namespace {

using nlohmann::json;
using plumbline::MapPoint;
using plumbline::Observation;
using plumbline::SlamMap;

const fs::path kTiny = TINY_SITE;

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

// The tiny site's map cut after its 10th keyframe into two models, as `plumbline map` lays out a
// reconstruction that split: models/0 and models/1 (COLMAP text) and map.json.
void WriteSplitMap(const fs::path& dir) {
  auto map = plumbline::ReadColmapText(kTiny / "map/colmap");
  ASSERT_TRUE(map.ok()) << map.error().message;
  SlamMap a, b;
  a.cameras = b.cameras = map->cameras;
  std::set<std::int64_t> in_b;
  for (std::size_t k = 0; k < map->keyframes.size(); ++k) {
    (k < 10 ? a : b).keyframes.push_back(map->keyframes[k]);
    if (k >= 10) in_b.insert(map->keyframes[k].id);
  }
  const plumbline::Sim3d other_from_map(
      1.7, Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.2, -0.4, 1).normalized())),
      Eigen::Vector3d(-3, 5, 1));
  for (auto& k : b.keyframes)
    k.cam_from_world = plumbline::TransformPose(k.cam_from_world, other_from_map);
  for (const MapPoint& p : map->points) {
    MapPoint pa = p, pb = p;
    pa.observations.clear(), pb.observations.clear();
    for (const Observation& ob : p.observations)
      (in_b.count(ob.keyframe_id) ? pb : pa).observations.push_back(ob);
    pb.position = other_from_map * p.position;
    for (MapPoint* q : {&pa, &pb}) {
      if (q->observations.size() < 2) continue;
      q->reference_keyframe = q->observations.front().keyframe_id;
      (q == &pa ? a : b).points.push_back(*q);
    }
  }
  json models = json::array();
  for (int m = 0; m < 2; ++m) {
    const SlamMap& part = m == 0 ? a : b;
    ASSERT_TRUE(plumbline::WriteColmapText(part, dir / "models" / std::to_string(m)).ok());
    json images = json::array();
    for (const auto& k : part.keyframes) images.push_back(k.image);
    models.push_back({{"folder", "models/" + std::to_string(m)}, {"images", images}});
  }
  std::ofstream(dir / "map.json") << json{
      {"format", "plumbline-colmap-maps"},
      {"models", models},
      {"images_left_out", json::array()}}.dump(1);
}

TEST(CliPlace, ASplitReconstructionsOtherModelIsPlacedByClicksOfItsOwn) {
  const fs::path dir = fs::path(SCRATCH_DIR) / "place" / "split";
  fs::remove_all(dir);
  fs::create_directories(dir);
  WriteSplitMap(dir / "map");
  const fs::path project = dir / "tiny.plumbline";
  CliRun r = Plumbline("new " + Q(project) + " --model " + Q(kTiny / "cad/model.glb") +
                       " --images " + Q(kTiny / "images") + " --map " + Q(dir / "map"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["map"]["keyframes"], 20) << "both models kept";
  EXPECT_NE(r.out.find("split into 2 models"), std::string::npos) << r.out;

  // The site's own clicks are in kf_0000, in the first model.
  std::ifstream truth_in(kTiny / "ground_truth.json");
  const json truth = json::parse(truth_in);
  const fs::path first_clicks = dir / "first.json";
  std::ofstream(first_clicks) << json{
      {"image", "kf_0000.jpg"},
      {"cad_points", truth["clicks"]["cad_points"]},
      {"pixels",
       truth["clicks"]["pixels"]}}.dump(1);
  r = Plumbline("register " + Q(project) + " --clicks " + Q(first_clicks));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["map_parts"], 2);
  EXPECT_EQ(j["registered_part_keyframes"], 10);
  // The other model is excluded (or re-localised by the model, when it can tell).
  const int excluded = j["keyframe_check"]["excluded"],
            relocalised = j["keyframe_check"]["relocalised"];
  EXPECT_EQ(excluded + relocalised, 10) << j["keyframe_check"].dump(1);

  if (excluded > 0) {
    // The engineer clicks a window in one of its images.
    const fs::path own_clicks = dir / "second.json";
    r = Plumbline("eval clicks " + Q(kTiny) + " --image kf_0013.jpg --out " + Q(own_clicks));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Clicks in a kept keyframe are refused, and leave the project as it was.
    r = Plumbline("place " + Q(project) + " --clicks " + Q(first_clicks));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("is not excluded"), std::string::npos) << r.err;
    r = Plumbline("place " + Q(project) + " --clicks " + Q(own_clicks) + " --truth " + Q(kTiny));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = json::parse(r.out);
    ASSERT_EQ(j["placed"].size(), 1u);
    EXPECT_EQ(j["placed"][0]["keyframes"].size(), static_cast<std::size_t>(excluded));
    EXPECT_LT(j["placed"][0]["ground_truth"]["max_center_error_m"].get<double>(), 0.05) << r.out;
    EXPECT_LT(j["placed"][0]["ground_truth"]["rotation_error_deg"].get<double>(), 0.3) << r.out;
    EXPECT_EQ(j["keyframe_check"]["excluded"], 0);
  }
  r = Plumbline("info " + Q(project));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["keyframe_check"]["excluded"], 0) << r.out;
  ASSERT_EQ(Plumbline("planes " + Q(project)).exit_code, 0);
  r = Plumbline("inspect " + Q(project) + " --quiet --truth " + Q(kTiny) + " --out " +
                Q(dir / "inspection"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json views = json::parse(r.out)["truth"]["views"];
  EXPECT_EQ(views["top_view_truly_whole"], views["seen_whole"]) << views.dump(1);
  EXPECT_EQ(views["views_measured_not_truly_showing_it_whole"], 0) << views.dump(1);
}

}  // namespace
