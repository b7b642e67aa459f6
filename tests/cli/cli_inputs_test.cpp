// The engineer's own data in, end to end through the real `plumbline` (issue 12): a project from
// a model, a folder of photos and a map (the simulator's, or the real COLMAP's of the tiny
// site's keyframes, or COLMAP's of a video made from them); register --clicks, planes, inspect;
// a project that survives being moved; bad input that leaves no project behind.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cli_run.hpp"

namespace {

using nlohmann::json;

const fs::path kTiny = TINY_SITE;

// A clean folder per test.
fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::path(SCRATCH_DIR) / "inputs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

json Json(const std::string& text) { return json::parse(text); }

// The site's ground-truth clicks as an engineer's clicks file: the keyframe named by its image.
fs::path ClicksFile(const fs::path& dir, const std::string& image_name = "") {
  std::ifstream in(kTiny / "ground_truth.json");
  const json truth = json::parse(in);
  const json& c = truth["clicks"];
  std::string image = image_name;
  for (const json& k : truth["keyframes"])
    if (image.empty() && k["id"] == c["keyframe"])
      image = fs::path(k["image"].get<std::string>()).filename();
  const fs::path file = dir / "clicks.json";
  std::ofstream(file)
      << json{{"image", image}, {"cad_points", c["cad_points"]}, {"pixels", c["pixels"]}}.dump(1);
  return file;
}

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string NewArgs(const fs::path& project, const fs::path& images, const std::string& map) {
  return "new " + Q(project) + " --model " + Q(kTiny / "cad/model.glb") + " --images " + Q(images) +
         " " + map;
}

TEST(CliNew, FromFilesThenRegisterPlanesAndInspect) {
  const fs::path dir = Fresh("from-files");
  const fs::path project = dir / "tiny.plumbline";
  CliRun r = Plumbline(NewArgs(project, kTiny / "images", "--map " + Q(kTiny / "map/colmap")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = Json(r.out);
  EXPECT_FALSE(j["registered"].get<bool>());
  EXPECT_EQ(j["map"]["keyframes"], 20);
  EXPECT_EQ(j["images"]["checked"], 20);
  EXPECT_EQ(j["model"]["elements"], 28);
  r = Plumbline("info " + Q(project));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = Json(r.out);
  EXPECT_FALSE(j["registered"].get<bool>());
  EXPECT_TRUE(j["missing_inputs"].empty());
  // Stored relative to the project file: both lie under the build folder.
  EXPECT_FALSE(fs::path(j["cad_model"].get<std::string>()).is_absolute()) << j["cad_model"];
  // Planes and queries need a registration, and say so.
  r = Plumbline("planes " + Q(project));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not registered"), std::string::npos) << r.err;

  r = Plumbline("register " + Q(project) + " --clicks " + Q(ClicksFile(dir)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = Json(r.out);
  EXPECT_EQ(j["keyframes"][0], 0);
  EXPECT_FALSE(j["second_keyframe_candidates"].empty());
  EXPECT_EQ(j["keyframe_check"]["agrees"], 20)
      << j["keyframe_check"].dump();  // every keyframe checked
  EXPECT_EQ(j["keyframe_check"]["excluded"], 0);
  r = Plumbline("info " + Q(project));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json(r.out)["keyframe_check"]["agrees"], 20);
  r = Plumbline("planes " + Q(project));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(Json(r.out)["planes"].size(), 1u);
  r = Plumbline("inspect " + Q(project) + " --truth " + Q(kTiny) + " --out " + Q(dir / "inspect"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = Json(r.out);
  EXPECT_EQ(j["truth"]["seen_whole_measured"], j["truth"]["seen_whole"]);
  EXPECT_GT(j["truth"]["seen_whole"].get<int>(), 0);
  EXPECT_LT(j["truth"]["rms_width_error_m"].get<double>(), 0.02);
}

TEST(CliNew, BadInputGivesAClearMessageAndNoProject) {
  const fs::path dir = Fresh("bad");
  const fs::path project = dir / "p.plumbline";
  struct Case {
    std::string args, expect;
  };
  // Images that the map names but the folder lacks.
  const fs::path few = dir / "few-images";
  fs::create_directories(few);
  for (const char* name : {"kf_0000.jpg", "kf_0001.jpg"})
    fs::copy_file(kTiny / "images" / name, few / name);
  std::ofstream(dir / "not-a-video.mp4") << "this is text, not a video";
  const std::vector<Case> cases = {
      {NewArgs(project, dir / "no-such-images", "--map " + Q(kTiny / "map/colmap")),
       "images folder not found"},
      {NewArgs(project, few, "--map " + Q(kTiny / "map/colmap")),
       "18 of the map's 20 keyframe images are missing"},
      {NewArgs(project, kTiny / "images", "--map " + Q(dir / "no-map")), "no-map"},
      {NewArgs(project, dir / "frames", "--mapper colmap --video " + Q(dir / "not-a-video.mp4")),
       "not-a-video.mp4"},
      {NewArgs(project, kTiny / "images", ""), "--map PATH"},
      {"new " + Q(project) + " --model " + Q(dir / "none.ifc") + " --images " +
           Q(kTiny / "images") + " --map " + Q(kTiny / "map/colmap"),
       "none.ifc"},
  };
  for (const Case& c : cases) {
    const CliRun r = Plumbline(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(project)) << c.args;
  }
  EXPECT_FALSE(fs::exists(dir / "frames"));  // a video that does not decode writes no frames

  // A project is not replaced without --force; clicks naming a keyframe the map lacks leave the
  // project as it was.
  ASSERT_EQ(
      Plumbline(NewArgs(project, kTiny / "images", "--map " + Q(kTiny / "map/colmap"))).exit_code,
      0);
  CliRun r = Plumbline(NewArgs(project, kTiny / "images", "--map " + Q(kTiny / "map/colmap")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  std::ifstream in(project, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(in)), {});
  r = Plumbline("register " + Q(project) + " --clicks " + Q(ClicksFile(dir, "kf_9999.jpg")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("kf_9999.jpg, which no keyframe of the map shows"), std::string::npos)
      << r.err;
  std::ifstream again(project, std::ios::binary);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), {}), before);
}

TEST(CliProject, SurvivesBeingMovedWithItsSiteAndCanBeRelinked) {
  const fs::path dir = Fresh("moved");
  fs::create_directories(dir / "a/tiny");
  fs::copy(kTiny, dir / "a/tiny", fs::copy_options::recursive);
  CliRun r = Plumbline("register " + Q(dir / "a/tiny") + " --out " + Q(dir / "a/tiny.plumbline"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  fs::rename(dir / "a", dir / "b");  // project and site move together, to another folder
  const fs::path project = dir / "b/tiny.plumbline";
  r = Plumbline("query " + Q(project) + " --point 3,2,0 --top 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The model moves on its own: the message says where it was looked for and how to point to it.
  fs::create_directories(dir / "elsewhere");
  fs::rename(dir / "b/tiny/cad/model.glb", dir / "elsewhere/model.glb");
  r = Plumbline("query " + Q(project) + " --point 3,2,0 --top 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("plumbline relink"), std::string::npos) << r.err;
  r = Plumbline("relink " + Q(project));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json(r.out)["missing"].size(), 1u);
  // Another model is refused; the moved one is taken.
  r = Plumbline("relink " + Q(project) + " --model " + Q(Shared("data/ifc/duplex.ifc")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not the project's model"), std::string::npos) << r.err;
  r = Plumbline("relink " + Q(project) + " --model " + Q(dir / "elsewhere/model.glb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Json(r.out)["missing"].empty());
  r = Plumbline("query " + Q(project) + " --point 3,2,0 --top 1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Registration errors of COLMAP's map of the tiny site against the truth, through
// `register SITE --map` (keyframes matched by image name).
json ErrorsOfMap(const fs::path& map, const fs::path& dir) {
  const CliRun r = Plumbline("register " + Q(kTiny) + " --map " + Q(map) + " --out " +
                             Q(dir / "check.plumbline"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? Json(r.out)["ground_truth"] : json();
}

TEST(CliColmap, FromThePhotosAloneWithTheRealColmap) {
  const fs::path dir = Fresh("colmap");
  const fs::path project = dir / "tiny.plumbline";
  CliRun r = Plumbline(NewArgs(project, kTiny / "images", "--mapper colmap --threads 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = Json(r.out);
  EXPECT_EQ(j["colmap"]["models"].size(), 1u);
  EXPECT_EQ(j["colmap"]["models"][0]["images"], 20);
  EXPECT_TRUE(j["colmap"]["images_left_out"].empty());
  EXPECT_NE(r.err.find("COLMAP: images registered"), std::string::npos)
      << r.err;  // progress on stderr
  EXPECT_TRUE(fs::exists(dir / "tiny.colmap/map.json"));
  r = Plumbline("register " + Q(project) + " --clicks " + Q(ClicksFile(dir)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(Plumbline("planes " + Q(project)).exit_code, 0);
  r = Plumbline("inspect " + Q(project) + " --truth " + Q(kTiny) + " --out " + Q(dir / "inspect"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = Json(r.out);
  // COLMAP's map of 20 640x360 keyframes of one facade is bent by a few decimetres (docs/inputs.md
  // measures it); the windows are still measured on images that show them, within 10 cm.
  EXPECT_EQ(j["truth"]["seen_whole_measured"], j["truth"]["seen_whole"]);
  EXPECT_LT(j["truth"]["rms_width_error_m"].get<double>(), 0.10);
  const json e = ErrorsOfMap(dir / "tiny.colmap", dir);
  ASSERT_TRUE(e.contains("refined")) << e.dump();
  EXPECT_LT(e["refined"]["center_error_m"].get<double>(), 0.5);
  EXPECT_LT(e["refined"]["rotation_error_deg"].get<double>(), 2.0);
  EXPECT_LT(e["refined"]["scale_error_rel"].get<double>(), 0.08);
}

TEST(CliColmap, FromAShortVideo) {
  // A video made from the tiny site's keyframes, in capture order, two frames per keyframe.
  const fs::path dir = Fresh("video");
  const fs::path video = dir / "flight.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5,
                           cv::Size(640, 360));
    ASSERT_TRUE(writer.isOpened());
    for (int k = 0; k < 20; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "kf_%04d.jpg", k);
      const cv::Mat frame = cv::imread((kTiny / "images" / name).string());
      ASSERT_FALSE(frame.empty()) << name;
      writer.write(frame);
      writer.write(frame);
    }
  }
  const fs::path project = dir / "video.plumbline";
  CliRun r = Plumbline(NewArgs(project, dir / "frames",
                               "--video " + Q(video) + " --every 2 --mapper colmap --threads 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = Json(r.out);
  EXPECT_EQ(j["images"]["checked"].get<int>(), j["map"]["keyframes"].get<int>());
  EXPECT_GE(j["map"]["keyframes"].get<int>(), 15);
  EXPECT_TRUE(fs::exists(dir / "frames/frame_000000.jpg"));
  // Frame 0 is keyframe 0, where the site's clicks were made.
  r = Plumbline("register " + Q(project) + " --clicks " + Q(ClicksFile(dir, "frame_000000.jpg")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Plumbline("planes " + Q(project)).exit_code, 0);
}

}  // namespace
