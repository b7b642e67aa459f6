// Placing excluded keyframes in the real plumbline-app under Xvfb (issue 12, "the same in the
// window"), driven by --script and checked through --dump-state and the saved file. The project:
// the tiny site's map split into two COLMAP models (as tests/cli/cli_place_test.cpp makes it),
// `plumbline new` + `plumbline register` with the site's clicks in kf_0000, so that the other
// model's 10 keyframes are excluded. In the window: Place excluded keyframes... lists them; four
// corners clicked on the model and in kf_0013 (the truth's clicks for it, `plumbline eval clicks`)
// place them next to the truth, Accept saves in place and the reopened project excludes none; the
// same clicks file makes `plumbline place` give the same poses. Clicks in a kept keyframe are
// refused in the window and the file is untouched, as it is by Cancel. Screenshots of the place
// mode are kept in SCRATCH_DIR/../app_place_screens.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Q(const fs::path& p) { return std::string(1, '\'').append(p.string()).append(1, '\''); }

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `plumbline ARGS`: its exit status; stdout in *out.
int Cli(const std::string& args, const fs::path& scratch, std::string* out) {
  const fs::path out_file = scratch / "cli.out";
  const std::string cmd = std::string(PLUMBLINE_CLI) + " " + args + " > " + Q(out_file) + " 2> " +
                          Q(scratch / "cli.err");
  const int status = std::system(cmd.c_str());
  *out = ReadText(out_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The tiny site's map cut after its 10th keyframe into two models, as `plumbline map` lays out a
// reconstruction that split (models/0, models/1 in COLMAP text, map.json); the second in a frame
// of its own. The same map as tests/cli/cli_place_test.cpp's WriteSplitMap.
void WriteSplitMap(const fs::path& dir) {
  auto map = ReadColmapText(fs::path(TINY_SITE) / "map/colmap");
  ASSERT_TRUE(map.ok()) << map.error().message;
  SlamMap a, b;
  a.cameras = b.cameras = map->cameras;
  std::set<std::int64_t> in_b;
  for (std::size_t k = 0; k < map->keyframes.size(); ++k) {
    (k < 10 ? a : b).keyframes.push_back(map->keyframes[k]);
    if (k >= 10) in_b.insert(map->keyframes[k].id);
  }
  const Sim3d other_from_map(
      1.7, Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.2, -0.4, 1).normalized())),
      Eigen::Vector3d(-3, 5, 1));
  for (auto& k : b.keyframes) k.cam_from_world = TransformPose(k.cam_from_world, other_from_map);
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
    ASSERT_TRUE(WriteColmapText(part, dir / "models" / std::to_string(m)).ok());
    json images = json::array();
    for (const auto& k : part.keyframes) images.push_back(k.image);
    models.push_back({{"folder", "models/" + std::to_string(m)}, {"images", images}});
  }
  std::ofstream(dir / "map.json") << json{
      {"format", "plumbline-colmap-maps"},
      {"models", models},
      {"images_left_out", json::array()}}.dump(1);
}

class AppPlaceGui : public ::testing::Test {
 protected:
  static fs::path Base() { return fs::path(SCRATCH_DIR) / "split"; }
  static fs::path Pristine() { return Base() / "split.plumbline"; }

  // Once for the suite: the split map, `plumbline new`, `plumbline register` on the site's clicks.
  static void MakeSplitProject() {
    fs::remove_all(Base());
    fs::create_directories(Base());
    WriteSplitMap(Base() / "map");
    const fs::path tiny = TINY_SITE;
    std::string out;
    ASSERT_EQ(Cli("new " + Q(Pristine()) + " --model " + Q(tiny / "cad/model.glb") + " --images " +
                      Q(tiny / "images") + " --map " + Q(Base() / "map"),
                  Base(), &out),
              0)
        << ReadText(Base() / "cli.err");
    // The site's own clicks (kf_0000, in the first model), naming the keyframe by its image.
    std::ifstream truth_in(tiny / "ground_truth.json");
    const json truth = json::parse(truth_in);
    const fs::path first_clicks = Base() / "first.clicks.json";
    std::ofstream(first_clicks) << json{
        {"image", "kf_0000.jpg"},
        {"cad_points", truth["clicks"]["cad_points"]},
        {"pixels",
         truth["clicks"]["pixels"]}}.dump(1);
    ASSERT_EQ(Cli("register " + Q(Pristine()) + " --clicks " + Q(first_clicks), Base(), &out), 0)
        << ReadText(Base() / "cli.err");
    const json j = json::parse(out);
    // The model cannot tell where the other part goes: all 10 of it excluded, none re-localised.
    ASSERT_EQ(j["keyframe_check"]["excluded"], 10) << out;
  }

  void SetUp() override {
    static bool made = false;
    if (!made) {
      MakeSplitProject();
      if (HasFatalFailure()) return;
      made = true;
    }
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(SCRATCH_DIR) / t->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    shots_ = fs::path(SCRATCH_DIR).parent_path() / "app_place_screens";
    fs::create_directories(shots_);
    project_ = dir_ / "split.plumbline";
    CopyProject(project_);
    Result<Site> site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // A copy of the registered split project at `file`, its inputs found from there.
  static void CopyProject(const fs::path& file) {
    Result<ProjectData> p = LoadProject(Pristine());
    ASSERT_TRUE(p.ok()) << p.error().message;
    RebaseInputPaths(*p, Pristine(), file);
    ASSERT_TRUE(SaveProject(*p, file).ok());
  }

  int RunApp(const std::string& script, const std::string& tag) {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    const std::string cmd = "XDG_CONFIG_HOME=" + Q(dir_ / "config") +
                            " xvfb-run -a -s '-screen 0 1600x1000x24' " +
                            std::string(PLUMBLINE_APP) + " " + Q(project_) + " --script " +
                            Q(script_file) + " > " + Q(dir_ / (tag + ".log")) + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  json ReadJson(const std::string& name) {
    std::ifstream in(dir_ / name);
    EXPECT_TRUE(in) << name << " was not written; app log in " << dir_;
    json j;
    if (in) in >> j;
    return j;
  }
  std::string Dump(const std::string& name) const {
    return "dump_state " + (dir_ / name).string() + "\n";
  }
  std::string Shot(const std::string& name) const {
    return "screenshot " + (shots_ / name).string() + "\n";
  }
  // Four corners on the model (the element looked at first, so that they are in view), then the
  // same four in the keyframe the wizard shows.
  static std::string CornerClicks(const std::string& element, const RegistrationClicks& clicks) {
    std::string script = "look_at_element " + element + "\nwait_frames 2\n";
    char line[160];
    for (const Eigen::Vector3d& p : clicks.cad_points) {
      std::snprintf(line, sizeof(line), "click_model_point %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
      script += line;
    }
    for (const Eigen::Vector2d& p : clicks.pixels) {
      std::snprintf(line, sizeof(line), "click_image %.6f %.6f\n", p.x(), p.y());
      script += line;
    }
    return script;
  }
  static bool Has(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  }
  // A window that some keyframe of the second model (map order 10-19, the excluded part) sees
  // whole through its true pose and none of the first does: only the placed keyframes can show it.
  std::string WindowOnlyTheSecondPartSees() const {
    const auto sees_whole = [this](const SiteKeyframeTruth& k, const SiteWindowTruth& w) {
      for (const Eigen::Vector3d& c : w.asbuilt_corners) {
        const std::optional<Eigen::Vector2d> px = site_.camera.Project(k.cam_from_cad * c);
        if (!px || px->x() < 10 || px->y() < 10 || px->x() > site_.camera.width - 11 ||
            px->y() > site_.camera.height - 11)
          return false;
      }
      return true;
    };
    for (const SiteWindowTruth& w : site_.windows) {
      bool first = false, second = false;
      for (std::size_t k = 0; k < site_.keyframes.size(); ++k)
        (k < 10 ? first : second) |= sees_whole(site_.keyframes[k], w);
      if (second && !first) return w.element;
    }
    return {};
  }

  fs::path dir_, shots_, project_;
  Site site_;
};

// The site's own clicks are in kf_0000, which the registration kept: Place refuses them with
// PlaceByClicks's message, in the window, and Cancel then leaves the file as it was.
TEST_F(AppPlaceGui, ClicksInAKeptKeyframeAreRefusedInTheWindowAndCancelLeavesTheFile) {
  const std::string before = ReadText(project_);
  RegistrationClicks clicks;
  clicks.cad_points = site_.clicks.cad_points;
  clicks.pixels = site_.clicks.pixels;
  const std::string script =
      "wait_idle\nwait_frames 3\n" + Dump("open.json") + Shot("project-with-excluded.png") +
      "wizard place\nwait_idle\nwait_frames 3\n" + Dump("place.json") + Shot("place-mode.png") +
      "wizard keyframe kf_0000.jpg\nwait_idle\n" + CornerClicks(site_.clicks.element, clicks) +
      "wizard run\nwait_idle\nwait_frames 3\n" + Dump("refused.json") + Shot("place-refused.png") +
      "wizard cancel\nwait_frames 2\n" + Dump("cancelled.json") + "quit\n";
  ASSERT_EQ(RunApp(script, "refused"), 0);

  const json open = ReadJson("open.json");
  EXPECT_EQ(open["keyframe_check"]["excluded"], 10) << open["keyframe_check"].dump();
  const json place = ReadJson("place.json");
  EXPECT_EQ(place["wizard"]["kind"], "place");
  EXPECT_EQ(place["mode"], "register");
  ASSERT_EQ(place["wizard"]["place_keyframes"].size(), 10u) << place["wizard"].dump();
  for (const json& k : place["wizard"]["place_keyframes"])
    EXPECT_GE(k["index"].get<int>(), 10) << k;
  // The chooser starts on the first excluded keyframe, and the image panel shows it.
  EXPECT_EQ(place["wizard"]["keyframe_index"], place["wizard"]["place_keyframes"][0]["index"]);
  EXPECT_EQ(place["shown_keyframe"]["index"], place["wizard"]["keyframe_index"]);
  EXPECT_TRUE(place["errors"].empty()) << place["errors"].dump();

  const json refused = ReadJson("refused.json");
  const json& result = refused["wizard"]["place_result"];
  ASSERT_FALSE(result.is_null()) << refused["wizard"].dump();
  EXPECT_FALSE(result["success"].get<bool>());
  EXPECT_TRUE(Has(result["message"], "is not excluded")) << result["message"];
  ASSERT_EQ(refused["errors"].size(), 1u) << refused["errors"].dump();
  EXPECT_TRUE(Has(refused["errors"][0], "place: ")) << refused["errors"][0];
  EXPECT_TRUE(Has(refused["errors"][0], "is not excluded")) << refused["errors"][0];
  EXPECT_EQ(refused["keyframe_check"]["excluded"], 10);

  const json cancelled = ReadJson("cancelled.json");
  EXPECT_TRUE(cancelled["wizard"]["session"].is_null());
  EXPECT_EQ(cancelled["mode"], "inspect");
  EXPECT_EQ(cancelled["keyframe_check"]["excluded"], 10);
  EXPECT_TRUE(ReadText(project_) == before) << "the project file changed";
}

// The truth's clicks for kf_0013 (in the excluded part): placed in the window, accepted into the
// same file, reopened with no keyframe excluded; the poses are the truth's and `plumbline place`'s.
TEST_F(AppPlaceGui, ExcludedKeyframesArePlacedInTheWindowAndSavedInPlace) {
  const fs::path truth_clicks = dir_ / "kf_0013.truth.json",
                 saved_clicks = dir_ / "kf_0013.clicks.json";
  std::string out;
  ASSERT_EQ(Cli("eval clicks " + Q(TINY_SITE) + " --image kf_0013.jpg --out " + Q(truth_clicks),
                dir_, &out),
            0);
  const std::string element = json::parse(out)["element"];
  Result<RegistrationClicks> clicks = ReadClicksJson(truth_clicks);
  ASSERT_TRUE(clicks.ok()) << clicks.error().message;

  // A window only the excluded part shows is queried before and after placing.
  const std::string only_second = WindowOnlyTheSecondPartSees();
  ASSERT_FALSE(only_second.empty());
  const std::string query = "search " + only_second + "\nwait_idle\n";
  const std::string script = "wait_idle\n" + query + Dump("query-before.json") +
                             "wizard place\nwait_idle\nwizard keyframe kf_0013.jpg\nwait_idle\n" +
                             CornerClicks(element, *clicks) + "save_clicks " +
                             saved_clicks.string() + "\nwizard run\nwait_idle\nwait_frames 3\n" +
                             Dump("placed.json") + Shot("place-result.png") +
                             "wizard accept\nwait_idle\nwait_frames 3\n" + Dump("accepted.json") +
                             Shot("after-place.png") + query + Dump("query-after.json") + "quit\n";
  ASSERT_EQ(RunApp(script, "place"), 0);

  const json placed = ReadJson("placed.json");
  ASSERT_TRUE(placed["errors"].empty()) << placed["errors"].dump();
  const json& w = placed["wizard"];
  EXPECT_EQ(w["kind"], "place");
  ASSERT_EQ(w["cad_points"].size(), 4u);
  ASSERT_EQ(w["pixels"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    // Snapped to the very CAD corner, and the click at 1/8 px through the magnifier.
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(w["cad_points"][i][d].get<double>(), clicks->cad_points[i][d], 1e-6);
    for (int d = 0; d < 2; ++d)
      EXPECT_NEAR(w["pixels"][i][d].get<double>(), clicks->pixels[i][d], 0.13);
  }
  const json& r = w["place_result"];
  ASSERT_TRUE(r["success"].get<bool>()) << r.dump();
  EXPECT_EQ(r["placed"], 10);
  EXPECT_EQ(r["keyframe_check"]["excluded"], 0) << r.dump();
  EXPECT_EQ(r["keyframe_check"]["relocalised"], 10) << r.dump();
  EXPECT_TRUE(w["result"]["success"].get<bool>());
  // The file is not written before Accept.
  EXPECT_EQ(placed["keyframe_check"]["excluded"], 10);

  const json accepted = ReadJson("accepted.json");
  ASSERT_TRUE(accepted["errors"].empty()) << accepted["errors"].dump();
  EXPECT_EQ(accepted["project"], project_.string());
  EXPECT_EQ(accepted["mode"], "inspect");
  EXPECT_EQ(accepted["keyframe_check"]["excluded"], 0) << accepted["keyframe_check"].dump();
  EXPECT_EQ(accepted["keyframe_check"]["relocalised"], 10) << accepted["keyframe_check"].dump();
  // The database was opened again: a query of the window only they show has views from the
  // placed keyframes (map indices 10-19), the best of them whole; while they were excluded it
  // had none from them.
  const auto placed_views = [](const json& dump) {
    int n = 0;
    for (const json& v : dump["selection"]["ranked_views"])
      n += v["keyframe_index"].get<int>() >= 10;
    return n;
  };
  const json query_before = ReadJson("query-before.json"),
             query_after = ReadJson("query-after.json");
  ASSERT_FALSE(query_before["selection"].is_null());
  ASSERT_FALSE(query_after["selection"].is_null());
  EXPECT_EQ(placed_views(query_before), 0) << query_before["selection"]["ranked_views"].dump();
  const json& after_views = query_after["selection"]["ranked_views"];
  ASSERT_FALSE(after_views.empty());
  EXPECT_GE(after_views[0]["keyframe_index"].get<int>(), 10) << after_views.dump();
  EXPECT_TRUE(after_views[0]["whole"].get<bool>()) << after_views.dump();

  // The saved file: no keyframe excluded, the placed ones next to the truth, its stored inputs as
  // they were. Measured: 5.2-6.8 cm and 0.36-0.37 deg from the window's clicks; `plumbline place`
  // with the exact truth clicks gives 3.7-4.0 cm and 0.12 deg (the CLI test asks 5 cm, 0.3 deg).
  // The difference is the magnifier's 1/8 px: the clicks land up to 0.12 px from the truth's, and
  // a 110 px wide window in one 640x360 keyframe places its group that sensitively.
  const Result<ProjectData> before = LoadProject(Pristine()), after = LoadProject(project_);
  ASSERT_TRUE(before.ok() && after.ok());
  Result<ProjectData> copied = LoadProject(Pristine());
  RebaseInputPaths(*copied, Pristine(), project_);
  EXPECT_EQ(after->images_dir, copied->images_dir);
  EXPECT_EQ(after->cad_model, copied->cad_model);
  bool all_found = false;
  const std::vector<Rigid3d> truth = TrueCamFromCadByImage(site_, after->map, &all_found);
  ASSERT_TRUE(all_found);
  int relocalised = 0;
  for (std::size_t k = 0; k < after->keyframe_checks.size(); ++k) {
    EXPECT_NE(after->keyframe_checks[k].state, "excluded") << after->map.keyframes[k].image;
    if (before->keyframe_checks[k].state != "excluded") continue;
    ++relocalised;
    EXPECT_EQ(after->keyframe_checks[k].state, "relocalised");
    EXPECT_LT((after->keyframe_cam_from_cad[k].Center() - truth[k].Center()).norm(), 0.10)
        << after->map.keyframes[k].image;
    EXPECT_LT(RotationAngleDeg(after->keyframe_cam_from_cad[k].rotation, truth[k].rotation), 0.5);
  }
  EXPECT_EQ(relocalised, 10);

  // The clicks the window saved make `plumbline place` do the same placement.
  const fs::path cli_project = dir_ / "cli.plumbline";
  CopyProject(cli_project);
  ASSERT_EQ(Cli("place " + Q(cli_project) + " --clicks " + Q(saved_clicks), dir_, &out), 0)
      << ReadText(dir_ / "cli.err");
  const Result<ProjectData> cli = LoadProject(cli_project);
  ASSERT_TRUE(cli.ok());
  for (std::size_t k = 0; k < cli->keyframe_cam_from_cad.size(); ++k) {
    EXPECT_LT(
        (cli->keyframe_cam_from_cad[k].Center() - after->keyframe_cam_from_cad[k].Center()).norm(),
        1e-4);
    EXPECT_LT(RotationAngleDeg(cli->keyframe_cam_from_cad[k].rotation,
                               after->keyframe_cam_from_cad[k].rotation),
              1e-4);
    EXPECT_EQ(cli->keyframe_checks[k].state, after->keyframe_checks[k].state);
  }
}

}  // namespace
}  // namespace plumbline
