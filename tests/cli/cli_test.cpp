// End-to-end tests of the `plumbline` executable: real files in, JSON or one error line out.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

TEST(CliInfo, DuplexIfc) {
  const CliRun r = Plumbline("info " + Shared("data/ifc/duplex.ifc"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "cad_model");
  EXPECT_EQ(j["elements_by_type"]["IfcWindow"], 24);
  EXPECT_EQ(j["elements_by_type"]["IfcDoor"], 14);
  EXPECT_EQ(j["up_axis"], nlohmann::json::array({0.0, 1.0, 0.0}));
  EXPECT_GT(j["triangles"].get<int>(), 10000);
}

TEST(CliInfo, PalaceColmap) {
  const CliRun r = Plumbline("info " + Shared("data/colmap/palace"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "slam_map");
  EXPECT_EQ(j["keyframes"], 11);
  EXPECT_EQ(j["points"], 1000);
  EXPECT_EQ(j["cameras"].size(), 11u);
  EXPECT_DOUBLE_EQ(j["mean_track_length"].get<double>(), 1.0);
  EXPECT_NEAR(j["mean_observations_per_keyframe"].get<double>(), 90.909, 1e-3);
}

TEST(CliInfo, SiteFolder) {
  const CliRun r = Plumbline(std::string("info ") + TINY_SITE);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "site");
  EXPECT_EQ(j["name"], "tiny");
  EXPECT_EQ(j["windows"], 12);
  EXPECT_EQ(j["cad_model"]["elements_by_type"]["IfcWindow"], 12);
  EXPECT_GT(j["map"]["points"].get<int>(), 1000);
  EXPECT_TRUE(j["has_ground_truth"].get<bool>());
}

TEST(CliInfo, BadInputGivesOneClearErrorAndExit2) {
  fs::create_directories(SCRATCH_DIR);
  const std::string truncated = std::string(SCRATCH_DIR) + "/truncated.ifc";
  {
    std::ifstream in(Shared("data/ifc/duplex.ifc"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  const std::string garbage = std::string(SCRATCH_DIR) + "/garbage.glb";
  std::ofstream(garbage, std::ios::binary) << "glTF\x02garbage that is not a model";
  const std::string empty_dir = std::string(SCRATCH_DIR) + "/empty-folder";
  fs::create_directories(empty_dir);
  for (const std::string& path :
       {std::string(SCRATCH_DIR) + "/no-such-file.ifc", truncated, garbage, empty_dir}) {
    const CliRun r = Plumbline("info " + path);
    EXPECT_EQ(r.exit_code, 2) << path;
    EXPECT_NE(r.err.find(fs::path(path).filename().string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(CliSynth, BadConfigExits2AndWritesNothing) {
  const std::string out = std::string(SCRATCH_DIR) + "/never-written";
  fs::remove_all(out);
  CliRun r = Plumbline("synth --preset tiny --set no_such_key=3 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_key"), std::string::npos) << r.err;
  r = Plumbline("synth --preset tiny --set bay_width_m=1 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bay_width_m"), std::string::npos) << r.err;
  r = Plumbline("synth --preset tiny --model " + std::string(SCRATCH_DIR) + "/missing.ifc --out " +
                out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.ifc"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(CliSynth, RefusesToOverwriteASiteWithoutForce) {
  const CliRun r = Plumbline(std::string("synth --preset tiny --out ") + TINY_SITE);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(std::string(TINY_SITE) + "/site.json"));
}

TEST(Cli, UnknownCommandAndUsage) {
  EXPECT_EQ(Plumbline("frobnicate").exit_code, 1);
  const CliRun help = Plumbline("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("synth"), std::string::npos);
}

}  // namespace

namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// A registered project to protect, made once.
std::string ExistingProject() {
  const std::string project = std::string(SCRATCH_DIR) + "/existing.plumbline";
  if (!fs::exists(project)) {
    const CliRun r = Plumbline(std::string("register ") + TINY_SITE + " --out " + project);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return project;
}

TEST(CliRegister, TinySiteReportsTheContractAndSavesAProject) {
  const std::string project = std::string(SCRATCH_DIR) + "/tiny.plumbline";
  fs::remove(project);
  const CliRun r = Plumbline(std::string("register ") + TINY_SITE + " --out " + project);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "refined");
  for (const char* k : {"scale", "rotation_wxyz", "translation"})
    EXPECT_TRUE(j["cad_from_map"].contains(k)) << k;
  EXPECT_TRUE(j["timings_ms"].contains("total"));
  EXPECT_TRUE(j.contains("residuals"));
  for (const char* m : {"paper", "refined"})
    for (const char* k : {"rotation_error_deg", "center_error_m", "scale_error_rel"})
      EXPECT_TRUE(j["ground_truth"][m].contains(k)) << m << " " << k;
  EXPECT_LT(j["ground_truth"]["refined"]["rotation_error_deg"].get<double>(), 0.05);
  EXPECT_LT(j["ground_truth"]["refined"]["center_error_m"].get<double>(), 0.02);
  EXPECT_LT(j["ground_truth"]["refined"]["scale_error_rel"].get<double>(), 0.002);
  EXPECT_TRUE(fs::exists(project));
  const CliRun info = Plumbline("info " + project);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto pj = nlohmann::json::parse(info.out);
  EXPECT_EQ(pj["kind"], "project");
  EXPECT_TRUE(pj["registered"].get<bool>());
  EXPECT_EQ(pj["method"], "refined");
}

TEST(CliRegister, BadInputExits2AndLeavesTheProjectUntouched) {
  const std::string project = ExistingProject();
  const std::string before = ReadAll(project);
  ASSERT_FALSE(before.empty());
  auto clicks_file = [](const std::string& name, const std::string& pixels,
                        const std::string& points) {
    const std::string path = std::string(SCRATCH_DIR) + "/" + name;
    std::ofstream(path) << "{\"keyframe\": 0, \"pixels\": " << pixels
                        << ", \"cad_points\": " << points << "}";
    return path;
  };
  const std::string square = "[[1,3,0],[3,3,0],[3,1,0],[1,1,0]]";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {clicks_file("collinear.json", "[[100,100],[200,100],[300,100],[400,100]]",
                   "[[1,3,0],[2,3,0],[3,3,0],[4,3,0]]"),
       "collinear"},
      {clicks_file("repeated.json", "[[100,100],[100,100],[300,200],[100,200]]", square),
       "same pixel"},
      {clicks_file("outside.json", "[[100,100],[200,100],[200,900],[100,200]]", square), "outside"},
      {clicks_file("three.json", "[[100,100],[200,100],[200,200]]", square), "exactly 4"},
  };
  for (const auto& [file, expect] : cases) {
    const CliRun r =
        Plumbline(std::string("register ") + TINY_SITE + " --clicks " + file + " --out " + project);
    EXPECT_EQ(r.exit_code, 2) << file;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    if (expect != "collinear") {
      EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    }
    EXPECT_TRUE(ReadAll(project) == before) << "project changed by a failed run: " << file;
  }
  // A missing site and an unreadable keyframe image.
  CliRun r = Plumbline("register " + std::string(SCRATCH_DIR) + "/no-site --out " + project);
  EXPECT_EQ(r.exit_code, 2);
  const std::string broken = std::string(SCRATCH_DIR) + "/broken-site";
  fs::remove_all(broken);
  fs::copy(TINY_SITE, broken, fs::copy_options::recursive);
  {
    // The clicked keyframe's image (the tiny site's clicks are in keyframe 0): a broken partner
    // image would only drop that candidate for the second keyframe.
    const std::string img = broken + "/images/kf_0000.jpg";
    const std::string bytes = ReadAll(img);
    std::ofstream(img, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  }
  r = Plumbline("register " + broken + " --out " + project);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("kf_0000.jpg"), std::string::npos) << r.err;
  EXPECT_TRUE(ReadAll(project) == before);
}

}  // namespace

#include <sqlite3.h>

namespace {

std::string RegisteredTinyProject() {
  const std::string project = std::string(SCRATCH_DIR) + "/query.plumbline";
  if (!fs::exists(project)) {
    const CliRun r = Plumbline(std::string("register ") + TINY_SITE + " --out " + project);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return project;
}

TEST(CliQuery, ElementRayAndPointFollowTheContract) {
  const std::string project = RegisteredTinyProject();
  // The first window of the site, by name; then a ray through its centre; then the point itself.
  std::ifstream gt(std::string(TINY_SITE) + "/ground_truth.json");
  const auto truth = nlohmann::json::parse(gt);
  const auto& w = truth["windows"][0];
  const std::string name = w["element"];
  CliRun r = Plumbline("query " + project + " --element " + name + " --top 3");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"hit", "element", "snapped_vertex", "nearest_map_point", "source_keyframe", "views"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["element"]["name"], name);
  EXPECT_EQ(j["element"]["type"], "IfcWindow");
  EXPECT_EQ(j["element"]["guid"].get<std::string>().size(), 22u);
  ASSERT_GE(j["views"].size(), 1u);
  EXPECT_LE(j["views"].size(), 3u);
  for (const char* k : {"keyframe", "image", "score", "visible_fraction"})
    EXPECT_TRUE(j["views"][0].contains(k)) << k;
  EXPECT_TRUE(fs::exists(j["views"][0]["image"].get<std::string>()));

  double c[3] = {0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a) c[a] += w["design_corners"][i][a].get<double>() / 4;
  const std::string ray = std::to_string(c[0]) + "," + std::to_string(c[1]) + "," +
                          std::to_string(c[2] + 8) + ",0,0,-1";
  r = Plumbline("query " + project + " --ray " + ray);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["element"]["name"], name);
  EXPECT_NEAR(j["hit"]["distance_m"].get<double>(), 8.0 + 0.12, 0.05);  // the recessed glass
  const std::string point =
      std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]);
  r = Plumbline("query " + project + " --point " + point);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["element"]["name"], name);
}

TEST(CliQuery, ErrorsAreJsonWithExit2) {
  const std::string project = RegisteredTinyProject();
  auto expect_error = [](const CliRun& r, const std::string& needle) {
    EXPECT_EQ(r.exit_code, 2) << r.out;
    const auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    ASSERT_TRUE(j.contains("error")) << r.out;
    EXPECT_NE(j["error"].get<std::string>().find(needle), std::string::npos) << j["error"];
  };
  expect_error(Plumbline("query " + project + " --ray 0,100,0,0,1,0"), "misses");
  expect_error(Plumbline("query " + project + " --element IfcWindow_nope"), "no element");
  expect_error(Plumbline("query " + project + " --ray 1,2,3"), "--ray");
  expect_error(Plumbline("query " + project), "exactly one");
  expect_error(Plumbline("query " + std::string(SCRATCH_DIR) + "/missing.plumbline --element x"),
               "missing.plumbline");
  // A project whose schema is older than this build.
  const std::string old = std::string(SCRATCH_DIR) + "/old-schema.plumbline";
  fs::copy_file(project, old, fs::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(old.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value = '0' WHERE key = 'schema_version'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  expect_error(Plumbline("query " + old + " --element x"), "schema");
}

}  // namespace

namespace {

TEST(CliPlanes, FitsAndKeepsPlanesInTheProject) {
  const std::string project = std::string(SCRATCH_DIR) + "/planes.plumbline";
  fs::remove(project);
  CliRun r = Plumbline(std::string("register ") + TINY_SITE + " --out " + project);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Plumbline("planes " + project);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["planes"].size(), 1u);
  // The tiny site's south wall face is z = 0 (normal +z): the largest plane.
  const auto& n = j["planes"][0]["normal"];
  EXPECT_GT(std::abs(n[2].get<double>()), std::cos(1.0 * M_PI / 180));
  EXPECT_NEAR(j["planes"][0]["offset"].get<double>(), 0.0, 0.02);
  const CliRun info = Plumbline("info " + project);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["planes"], j["planes"].size());
  // Unregistered or missing projects are refused.
  EXPECT_EQ(Plumbline("planes " + std::string(SCRATCH_DIR) + "/none.plumbline").exit_code, 2);
}

// Without --region, `texture` takes the region the workstation saved in the project (schema 4's
// region table); --region still overrides it.
TEST(CliTexture, UsesTheProjectsSavedRegion) {
  const std::string project = std::string(SCRATCH_DIR) + "/region.plumbline";
  fs::remove(project);
  ASSERT_EQ(Plumbline(std::string("register ") + TINY_SITE + " --out " + project).exit_code, 0);
  ASSERT_EQ(Plumbline("planes " + project).exit_code, 0);
  std::ifstream truth(std::string(TINY_SITE) + "/ground_truth.json");
  const auto windows = nlohmann::json::parse(truth)["windows"];
  const std::string window = windows[0]["element"];
  const std::string out = std::string(SCRATCH_DIR) + "/region.glb";
  auto width_of_first_plane = [](const nlohmann::json& report) {
    const auto& c = report["planes"][0]["corners_in_cad"];
    double d = 0;
    for (int k = 0; k < 3; ++k) d += std::pow(c[1][k].get<double>() - c[0][k].get<double>(), 2);
    return std::sqrt(d);
  };
  CliRun all = Plumbline("texture " + project + " --out " + out + " --texel-size 0.05");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(all.err.find("project's region"), std::string::npos) << all.err;
  const double wall_width = width_of_first_plane(nlohmann::json::parse(all.out));

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(project.c_str(), &db), SQLITE_OK);
  const std::string sql = "INSERT INTO region VALUES (0, '" + window + "');";
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
  CliRun saved = Plumbline("texture " + project + " --out " + out + " --texel-size 0.05");
  ASSERT_EQ(saved.exit_code, 0) << saved.err;
  EXPECT_NE(saved.err.find("the project's region, 1 element"), std::string::npos) << saved.err;
  const auto report = nlohmann::json::parse(saved.out);
  ASSERT_EQ(report["planes"].size(), 1u);
  // Bounded by the window (about 1-2 m wide), not the wall.
  const double window_width = width_of_first_plane(report);
  EXPECT_LT(window_width, 0.5 * wall_width);
  EXPECT_NEAR(window_width, windows[0]["design_width_m"].get<double>(), 0.2);

  CliRun other = Plumbline("texture " + project + " --out " + out + " --texel-size 0.05 --region " +
                           windows[1]["element"].get<std::string>());
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_EQ(other.err.find("project's region"), std::string::npos) << other.err;
}

}  // namespace

namespace {

TEST(CliMeasure, PlaneAndPaperMethodsAndErrors) {
  const std::string project = RegisteredTinyProject();
  // Keyframe 0 sees the registration window whole: measure its top edge from the true clicks.
  std::ifstream gt(std::string(TINY_SITE) + "/ground_truth.json");
  const auto truth = nlohmann::json::parse(gt);
  const auto& px = truth["clicks"]["pixels_true"];
  std::string element = truth["clicks"]["element"];
  double width = 0;
  for (const auto& w : truth["windows"])
    if (w["element"] == element) width = w["asbuilt_width_m"];
  const std::string from =
      std::to_string(px[0][0].get<double>()) + "," + std::to_string(px[0][1].get<double>());
  const std::string to =
      std::to_string(px[1][0].get<double>()) + "," + std::to_string(px[1][1].get<double>());
  CliRun r = Plumbline("measure " + project + " --keyframe 0 --from " + from + " --to " + to);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "plane");
  EXPECT_NEAR(j["distance_m"].get<double>(), width, 0.02);
  EXPECT_GT(j["sigma_m"].get<double>(), 0.0);
  r = Plumbline("measure " + project + " --keyframe 0 --from " + from + " --to " + to +
                " --method paper");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "paper");
  EXPECT_NEAR(j["distance_m"].get<double>(), width, 0.15);
  // Errors: outside the image, an unknown keyframe, a malformed pixel.
  r = Plumbline("measure " + project + " --keyframe 0 --from -10,5 --to " + to);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("outside"), std::string::npos) << r.err;
  EXPECT_EQ(
      Plumbline("measure " + project + " --keyframe 999 --from " + from + " --to " + to).exit_code,
      2);
  EXPECT_EQ(Plumbline("measure " + project + " --keyframe 0 --from 1,2,3 --to " + to).exit_code, 2);
  // --snap: clicks 1.5 px off the true corners come back to them (detected corners first).
  const std::string off_from = std::to_string(px[0][0].get<double>() + 1.5) + "," +
                               std::to_string(px[0][1].get<double>() - 1.5);
  r = Plumbline("measure " + project + " --keyframe 0 --from " + off_from + " --to " + to +
                " --snap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["from_px"][0].get<double>(), px[0][0].get<double>(), 1.0);
  EXPECT_NEAR(j["from_px"][1].get<double>(), px[0][1].get<double>(), 1.0);
  EXPECT_NEAR(j["distance_m"].get<double>(), width, 0.02);
  r = Plumbline("measure " + project + " --keyframe 0 --from 3,3 --to " + to + " --snap");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot snap"), std::string::npos) << r.err;
}

TEST(CliInspect, FlagsTheWiderWindowsAndWritesJsonAndCsv) {
  const std::string project = RegisteredTinyProject();
  const std::string out = std::string(SCRATCH_DIR) + "/inspect-cli";
  fs::remove_all(out);
  CliRun r =
      Plumbline("inspect " + project + " --out " + out + " --truth " + TINY_SITE + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["measured"].get<int>(), 0);
  EXPECT_EQ(j["flagged"], j["measured"]);
  EXPECT_EQ(j["truth"]["seen_whole_measured"], j["truth"]["seen_whole"]);
  EXPECT_EQ(j["truth"]["false_flags"], 0);
  EXPECT_LT(j["truth"]["max_abs_width_error_m"].get<double>(), 0.02);
  EXPECT_TRUE(fs::exists(out + "/inspection.json"));
  EXPECT_TRUE(fs::exists(out + "/inspection.csv"));
  const auto file = nlohmann::json::parse(ReadAll(out + "/inspection.json"));
  EXPECT_EQ(file["windows"].size(), j["windows"].get<size_t>());
  // A looser tolerance than the 18 cm widening flags nothing.
  r = Plumbline("inspect " + project + " --out " + out + " --tolerance 0.5 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["flagged"], 0);
  // Errors: no project, a bad tolerance, a site that is not one.
  r = Plumbline("inspect " + std::string(SCRATCH_DIR) + "/no-such.plumbline --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no-such.plumbline"), std::string::npos) << r.err;
  EXPECT_EQ(Plumbline("inspect " + project + " --tolerance -1").exit_code, 2);
  EXPECT_EQ(Plumbline("inspect " + project + " --truth " + std::string(SCRATCH_DIR) + "/no-site")
                .exit_code,
            2);
}

}  // namespace

namespace {

TEST(CliEval, PaperExperimentOnTheTinySiteFollowsTheContract) {
  const std::string out = std::string(SCRATCH_DIR) + "/eval-tiny";
  const CliRun r = Plumbline(std::string("eval paper ") + TINY_SITE + " --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["windows"], 4);  // the south facade's four windows: the only ones flown
  EXPECT_EQ(j["distances"], 16);
  for (const char* m : {"paper", "plane"})
    for (const char* k : {"mse_cm2", "mean_width_m", "mean_height_m", "std_width_cm",
                          "std_height_cm", "std_combined_cm"})
      EXPECT_TRUE(j["methods"][m].contains(k)) << m << " " << k;
  for (const char* q : {"width", "height"})
    for (const char* k : {"t", "t_critical", "p_two_tail"})
      EXPECT_TRUE(j["t_test"][q].contains(k)) << q << " " << k;
  for (const char* k : {"sample", "width_height", "interaction"})
    EXPECT_TRUE(j["anova"].contains(k)) << k;
  // The plane method is the more accurate on the same clicks; widths are the built 2.01 m.
  EXPECT_LT(j["methods"]["plane"]["mse_cm2"].get<double>(),
            j["methods"]["paper"]["mse_cm2"].get<double>());
  EXPECT_NEAR(j["methods"]["plane"]["mean_width_m"].get<double>(), 2.01168, 0.03);
  EXPECT_TRUE(fs::exists(out + "/figure6.png"));
  // With the magnifier's snap on the plane method's clicks, the same clicks measure better.
  const CliRun snapped =
      Plumbline(std::string("eval paper ") + TINY_SITE + " --json --snap --out " + out);
  ASSERT_EQ(snapped.exit_code, 0) << snapped.err;
  const auto js = nlohmann::json::parse(snapped.out);
  EXPECT_EQ(js["snap_plane_clicks"], true);
  EXPECT_EQ(js["methods"]["paper"]["mse_cm2"], j["methods"]["paper"]["mse_cm2"]);
  EXPECT_LT(js["methods"]["plane"]["mse_cm2"].get<double>(),
            j["methods"]["plane"]["mse_cm2"].get<double>());
  // Bad input.
  EXPECT_EQ(Plumbline("eval paper " + std::string(SCRATCH_DIR) + "/no-site").exit_code, 2);
  EXPECT_EQ(Plumbline(std::string("eval paper ") + TINY_SITE + " --click-noise -1").exit_code, 2);
}

}  // namespace
