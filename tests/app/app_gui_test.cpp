// The real plumbline-app under Xvfb (Mesa llvmpipe), driven by --script, checked through
// --dump-state and the framebuffer: click-to-query selects the clicked window and shows a view of
// it, a two-click measurement at the projected ground-truth corners gives the as-built width
// within 2 cm and comes back after save and reopen, the highlight is drawn where the window
// projects, and broken inputs are errors in the window, never a crash.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "screen_of.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// As src/app/model_mesh.hpp kHighlightRgb: the selected element is drawn unlit in this colour.
constexpr int kHighlight[3] = {255, 128, 0};

class AppGui : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(t->test_suite_name()) + "." + t->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::path(SCRATCH_DIR) / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Result<Site> site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
    ASSERT_TRUE(site_.has_ground_truth);
    // A copy, so that saving in one test cannot change what another opens.
    project_ = dir_ / "tiny.plumbline";
    // Its inputs stay where they are: stored relative to the copy, they are found from there.
    Result<ProjectData> original = LoadProject(TINY_PROJECT);
    ASSERT_TRUE(original.ok()) << original.error().message;
    RebaseInputPaths(*original, TINY_PROJECT, project_);
    ASSERT_TRUE(SaveProject(*original, project_).ok());
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Runs the app on `args` with `script`; returns its exit status (-1 when it did not exit).
  int RunApp(const std::string& args, const std::string& script, const std::string& tag) {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    // The recent-projects list goes to the test's folder, not the user's ~/.config.
    const std::string cmd = "XDG_CONFIG_HOME='" + (dir_ / "config").string() +
                            "' xvfb-run -a -s '-screen 0 1600x1000x24' " +
                            std::string(PLUMBLINE_APP) + " " + args + " --script '" +
                            script_file.string() + "' > '" + (dir_ / (tag + ".log")).string() +
                            "' 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  json ReadJson(const fs::path& file) {
    std::ifstream in(file);
    EXPECT_TRUE(in) << file << " was not written; app log in " << dir_;
    json j;
    if (in) in >> j;
    return j;
  }
  std::string Q(const fs::path& p) const {
    return std::string(1, '\'').append(p.string()).append(1, '\'');
  }

  // The window to inspect: the first one that some ground-truth keyframe sees whole.
  int SeenWindow() const {
    for (std::size_t w = 0; w < site_.windows.size(); ++w)
      for (std::size_t k = 0; k < site_.keyframes.size(); ++k)
        if (SeesWhole(static_cast<int>(k), static_cast<int>(w), 20)) return static_cast<int>(w);
    return -1;
  }
  // All four as-built corners of window w project at least margin_px inside keyframe k's image.
  bool SeesWhole(int k, int w, double margin_px) const {
    for (const Eigen::Vector3d& c : site_.windows[w].asbuilt_corners) {
      const std::optional<Eigen::Vector2d> px = Pixel(k, c);
      if (!px || px->x() < margin_px || px->y() < margin_px ||
          px->x() > site_.camera.width - 1 - margin_px ||
          px->y() > site_.camera.height - 1 - margin_px)
        return false;
    }
    return true;
  }
  std::optional<Eigen::Vector2d> Pixel(int k, const Eigen::Vector3d& p_in_cad) const {
    return site_.camera.Project(site_.keyframes[k].cam_from_cad * p_in_cad);
  }
  std::string SelectScript(const std::string& element) const {
    return "wait_idle\nlook_at_element " + element + "\nwait_frames 2\n";
  }
  // The registration wizard's clicks: the site's four CAD corners on the model, then its four
  // (noisy) pixels in the keyframe.
  static std::string CornerClicks(const SiteClicks& clicks) {
    std::string script;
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

  fs::path dir_, project_;
  Site site_;
};

using app_test::ScreenOf;

// Share of the 5x5 pixels around `at` within 10 of the highlight colour.
double HighlightShare(const cv::Mat& bgr, const Eigen::Vector2d& at) {
  int hits = 0, total = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = static_cast<int>(std::floor(at.x())) + dx,
                y = static_cast<int>(std::floor(at.y())) + dy;
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      ++total;
      hits += std::abs(p[2] - kHighlight[0]) <= 10 && std::abs(p[1] - kHighlight[1]) <= 10 &&
              std::abs(p[0] - kHighlight[2]) <= 10;
    }
  return total ? static_cast<double>(hits) / total : 0;
}

// Pixels of the map points' colour (model_painter.cpp: 0.10, 0.62, 0.32), within 12 a channel.
int MapPointPixels(const cv::Mat& bgr) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      n += std::abs(p[2] - 26) <= 12 && std::abs(p[1] - 158) <= 12 && std::abs(p[0] - 82) <= 12;
    }
  return n;
}

// The map's level of detail (issue 16): --point-budget N draws N of the points, an even
// subsample; 0 draws every one. The tiny map's 4,353 points are under the default budget.
TEST_F(AppGui, APointBudgetDrawsThatManyOfTheMapsPoints) {
  const auto run = [&](const std::string& budget, const std::string& tag) {
    const std::string script = "wait_idle\nwait_frames 2\nscreenshot " +
                               (dir_ / (tag + ".png")).string() + "\ndump_state " +
                               (dir_ / (tag + ".json")).string() + "\nquit\n";
    EXPECT_EQ(RunApp(Q(project_) + budget, script, tag), 0);
    return std::pair{cv::imread((dir_ / (tag + ".png")).string(), cv::IMREAD_COLOR),
                     ReadJson(dir_ / (tag + ".json"))};
  };
  const auto [all_png, all] = run("", "all");
  const auto [few_png, few] = run(" --point-budget 400", "few");
  ASSERT_FALSE(all_png.empty());
  ASSERT_FALSE(few_png.empty());
  const std::size_t total = all["layers"]["points_drawn"].get<std::size_t>();
  EXPECT_GT(total, 4000u);
  EXPECT_EQ(all["layers"]["point_budget"].get<int>(), 100000);
  EXPECT_EQ(few["layers"]["points_drawn"].get<std::size_t>(), 400u);
  const int all_px = MapPointPixels(all_png), few_px = MapPointPixels(few_png);
  std::printf("map point pixels: every point %d, 400 of %zu points %d\n", all_px, total, few_px);
  EXPECT_GT(few_px, 0);
  EXPECT_LT(few_px, all_px / 3);
}

// While the orbit camera moves the 3D view is drawn at half resolution with a quarter of the
// points (issue 16 item 7); a still view is the full-resolution view, pixel for pixel.
TEST_F(AppGui, TheViewIsDrawnAtHalfResolutionWhileItMovesAndInFullWhenStill) {
  const auto run = [&](const std::string& flag, const std::string& tag) {
    const std::string script =
        "wait_idle\nwait_frames 2\ndrag 600 400 720 430 left 20\n"
        "wait_frames 3\nscreenshot " +
        (dir_ / (tag + ".png")).string() + "\ndump_state " + (dir_ / (tag + ".json")).string() +
        "\nquit\n";
    EXPECT_EQ(RunApp(Q(project_) + flag, script, tag), 0);
    return std::pair{cv::imread((dir_ / (tag + ".png")).string(), cv::IMREAD_COLOR),
                     ReadJson(dir_ / (tag + ".json"))};
  };
  const auto [half_png, half] = run("", "half");
  const auto [full_png, full] = run(" --full-resolution", "full");
  ASSERT_FALSE(half_png.empty());
  ASSERT_FALSE(full_png.empty());
  EXPECT_EQ(half["layers"]["motion_divisor"].get<int>(), 2);
  EXPECT_EQ(full["layers"]["motion_divisor"].get<int>(), 1);
  // The drag moved the camera in most of its 20 frames, each drawn reduced; none with the flag.
  EXPECT_GE(half["layers"]["frames_reduced"].get<int>(), 10);
  EXPECT_EQ(full["layers"]["frames_reduced"].get<int>(), 0);
  EXPECT_FALSE(half["layers"]["view_moving"].get<bool>());
  // Both runs end at the same camera, and there the view is the same, pixel for pixel.
  EXPECT_EQ(half["view_camera"]["eye"], full["view_camera"]["eye"]);
  const json& r = half["view_camera"]["viewport"];
  const cv::Rect view(r[0].get<int>(), r[1].get<int>(), r[2].get<int>(), r[3].get<int>());
  ASSERT_GT(view.area(), 0);
  EXPECT_EQ(cv::norm(half_png(view), full_png(view), cv::NORM_INF), 0);
}

TEST_F(AppGui, ClickingAWindowSelectsItShowsAViewOfItAndHighlightsIt) {
  const int w = SeenWindow();
  ASSERT_GE(w, 0) << "no window of the tiny site is seen whole";
  const std::string element = site_.windows[w].element;
  const std::string script = SelectScript(element) + "screenshot " +
                             (dir_ / "before.png").string() + "\nclick_model_element " + element +
                             "\nwait_idle\nscreenshot " + (dir_ / "after.png").string() +
                             "\ndump_state " + (dir_ / "state.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp(Q(project_), script, "click"), 0);
  const json s = ReadJson(dir_ / "state.json");
  ASSERT_TRUE(s["errors"].empty()) << s["errors"].dump();
  ASSERT_FALSE(s["selection"].is_null());
  EXPECT_EQ(s["selection"]["name"], element);
  ASSERT_FALSE(s["selection"]["ranked_views"].empty());
  EXPECT_TRUE(s["selection"]["ranked_views"][0]["whole"].get<bool>());
  // The shown keyframe is the best view and sees the whole as-built window (ground truth).
  const json& shown = s["shown_keyframe"];
  ASSERT_FALSE(shown.is_null());
  EXPECT_TRUE(shown["loaded"].get<bool>()) << shown.dump();
  EXPECT_EQ(shown["id"], s["selection"]["ranked_views"][0]["keyframe"]);
  EXPECT_TRUE(SeesWhole(shown["index"].get<int>(), w, 0)) << "keyframe " << shown["id"];

  // The highlight is drawn where the window's face centre (ground truth, as designed) projects,
  // and was not there before the click.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : site_.windows[w].design_corners) centre += c / 4;
  const Eigen::Vector2d at = ScreenOf(s["view_camera"], centre);
  const cv::Mat before = cv::imread((dir_ / "before.png").string()),
                after = cv::imread((dir_ / "after.png").string());
  ASSERT_FALSE(before.empty());
  ASSERT_FALSE(after.empty());
  EXPECT_EQ(after.cols, s["window"][0].get<int>());
  EXPECT_GE(HighlightShare(after, at), 0.8) << "at " << at.transpose();
  EXPECT_EQ(HighlightShare(before, at), 0.0) << "at " << at.transpose();
}

TEST_F(AppGui, TwoClicksAtTheTrueCornersMeasureTheAsBuiltWidthAndSurviveSaveAndReopen) {
  const int w = SeenWindow();
  ASSERT_GE(w, 0);
  const SiteWindowTruth& window = site_.windows[w];
  // Which keyframe the app shows for the window.
  ASSERT_EQ(RunApp(Q(project_),
                   "wait_idle\nsearch " + window.element + "\nwait_idle\ndump_state " +
                       (dir_ / "shown.json").string() + "\nquit\n",
                   "shown"),
            0);
  const json shown = ReadJson(dir_ / "shown.json");
  ASSERT_FALSE(shown["shown_keyframe"].is_null()) << shown["errors"].dump();
  const int k = shown["shown_keyframe"]["index"].get<int>();
  const std::optional<Eigen::Vector2d> tl = Pixel(k, window.asbuilt_corners[0]);
  const std::optional<Eigen::Vector2d> tr = Pixel(k, window.asbuilt_corners[1]);
  ASSERT_TRUE(tl && tr);

  char clicks[256];
  std::snprintf(clicks, sizeof(clicks), "click_image %.6f %.6f\nclick_image %.6f %.6f\n", tl->x(),
                tl->y(), tr->x(), tr->y());
  const std::string script = "wait_idle\nsearch " + window.element + "\nwait_idle\nmode measure\n" +
                             clicks + "key ctrl+s\nwait_idle\ndump_state " +
                             (dir_ / "measured.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp(Q(project_), script, "measure"), 0);
  const json m = ReadJson(dir_ / "measured.json");
  ASSERT_TRUE(m["errors"].empty()) << m["errors"].dump();
  EXPECT_EQ(m["shown_keyframe"]["index"].get<int>(), k);
  ASSERT_EQ(m["measurements"].size(), 1u);
  const json& got = m["measurements"][0];
  EXPECT_NEAR(got["distance_m"].get<double>(), window.asbuilt_width_m, 0.02);
  EXPECT_GT(got["sigma_m"].get<double>(), 0.0);
  // The clicks land where aimed, to the magnifier's resolution (1/8 px: click_image clicks in it).
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(got["from_px"][i].get<double>(), (*tl)[i], 0.126);
    EXPECT_NEAR(got["to_px"][i].get<double>(), (*tr)[i], 0.126);
  }
  EXPECT_FALSE(m["measurements_unsaved"].get<bool>());

  // Saved in the project (schema 3 and later): it loads back, and a new window shows it again.
  const Result<ProjectData> saved = LoadProject(project_);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  ASSERT_EQ(saved->measurements.size(), 1u);
  EXPECT_EQ(saved->measurements[0].distance_m, got["distance_m"].get<double>());
  ASSERT_EQ(
      RunApp(Q(project_), "wait_idle\ndump_state " + (dir_ / "reopened.json").string() + "\nquit\n",
             "reopen"),
      0);
  const json r = ReadJson(dir_ / "reopened.json");
  ASSERT_EQ(r["measurements"].size(), 1u);
  EXPECT_EQ(r["measurements"][0]["distance_m"], got["distance_m"]);
}

// The registration wizard (paper section 5.1) on the unregistered tiny site, as an engineer does
// it: four corners of the registration window clicked on the model (snapped to its vertices), the
// same corners clicked in keyframe 0 through the magnifier, Register, then Accept. The result is
// the truth's (scale, residuals), the edges are reprojected, the saved project reopens registered.
TEST_F(AppGui, RegistrationWizardRegistersASiteAndSavesTheProject) {
  const SiteClicks& clicks = site_.clicks;
  std::string script = "wait_idle\nlook_at_element " + clicks.element + "\nwait_frames 2\n";
  script += CornerClicks(clicks);
  const fs::path saved = dir_ / "registered.plumbline";
  script += "wizard run\nwait_idle\ndump_state " + (dir_ / "result.json").string() +
            "\nwizard accept " + saved.string() + "\nwait_idle\ndump_state " +
            (dir_ / "accepted.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp("--register " + Q(TINY_SITE), script, "wizard"), 0);

  const json r = ReadJson(dir_ / "result.json");
  ASSERT_TRUE(r["errors"].empty()) << r["errors"].dump();
  const json& w = r["wizard"];
  ASSERT_EQ(w["cad_points"].size(), 4u);
  ASSERT_EQ(w["pixels"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(w["cad_points"][i][a].get<double>(), clicks.cad_points[i][a], 1e-5);
    for (int a = 0; a < 2; ++a)
      EXPECT_NEAR(w["pixels"][i][a].get<double>(), clicks.pixels[i][a], 0.126);
  }
  ASSERT_FALSE(w["result"].is_null());
  ASSERT_TRUE(w["result"]["success"].get<bool>()) << w["result"]["message"];
  EXPECT_NEAR(w["result"]["cad_from_map"]["scale"].get<double>(), site_.cad_from_map.scale,
              0.005 * site_.cad_from_map.scale);
  // The clicked pixels are as-built corners, the CAD points the design's: the true pose leaves
  // residuals too, and the registered pose about the same.
  double sum_sq = 0;
  for (int i = 0; i < 4; ++i)
    sum_sq += (*Pixel(clicks.keyframe, clicks.cad_points[i]) - clicks.pixels[i]).squaredNorm();
  EXPECT_NEAR(w["result"]["rms_px"].get<double>(), std::sqrt(sum_sq / 4), 1.5);
  EXPECT_GT(w["result"]["edge_polylines"].get<int>(), 20);

  const json a = ReadJson(dir_ / "accepted.json");
  ASSERT_TRUE(a["errors"].empty()) << a["errors"].dump();
  EXPECT_TRUE(a["project_open"].get<bool>());
  EXPECT_EQ(a["project"], saved.string());
  EXPECT_EQ(a["mode"], "inspect");
  const Result<ProjectData> p = LoadProject(saved);
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_TRUE(p->registered);
  EXPECT_EQ(p->registration.method, "refined");
  EXPECT_FALSE(p->planes.empty());
  EXPECT_NEAR(p->registration.cad_from_map.scale,
              w["result"]["cad_from_map"]["scale"].get<double>(), 1e-12);
}

// "Register this project again": the wizard on the open project's own map and model.
TEST_F(AppGui, RegistrationWizardRegistersTheOpenProjectAgain) {
  const SiteClicks& clicks = site_.clicks;
  std::string script =
      "wait_idle\nwizard again\nwait_idle\nlook_at_element " + clicks.element + "\nwait_frames 2\n";
  script += CornerClicks(clicks);
  const fs::path saved = dir_ / "again.plumbline";
  script += "wizard run\nwait_idle\nwizard accept " + saved.string() + "\nwait_idle\ndump_state " +
            (dir_ / "again.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp(Q(project_), script, "again"), 0);
  const json a = ReadJson(dir_ / "again.json");
  ASSERT_TRUE(a["errors"].empty()) << a["errors"].dump();
  ASSERT_TRUE(a["wizard"]["result"]["success"].get<bool>());
  EXPECT_EQ(a["project"], saved.string());
  const Result<ProjectData> before = LoadProject(project_), after = LoadProject(saved);
  ASSERT_TRUE(before.ok() && after.ok());
  // The same clicks as `plumbline register` used: the same alignment, to the solver's noise.
  EXPECT_NEAR(after->registration.cad_from_map.scale, before->registration.cad_from_map.scale,
              1e-4 * before->registration.cad_from_map.scale);
  EXPECT_LT(
      (after->registration.cad_from_map.translation - before->registration.cad_from_map.translation)
          .norm(),
      0.01);
}

// Work not yet saved is never thrown away: File > Open and Open site are refused while the
// region is unsaved (the project stays open with it); after Ctrl+S the same Open goes through.
TEST_F(AppGui, OpeningAProjectOrSiteOverUnsavedWorkIsRefused) {
  const std::string e = site_.windows[0].element;
  const std::string script =
      "wait_idle\nlook_at_element " + e + "\nwait_frames 2\nregion_click " + e +
      "\nwait_frames 2\nopen " + project_.string() + "\nwait_idle\nopen_site " +
      std::string(TINY_SITE) + "\nwait_idle\ndump_state " + (dir_ / "refused.json").string() +
      "\nkey ctrl+s\nwait_idle\nopen " + project_.string() + "\nwait_idle\ndump_state " +
      (dir_ / "reopened.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp(Q(project_), script, "unsaved"), 0);
  const json r = ReadJson(dir_ / "refused.json");
  ASSERT_EQ(r["errors"].size(), 2u) << r["errors"].dump();
  for (const json& error : r["errors"])
    EXPECT_NE(error.get<std::string>().find("unsaved region"), std::string::npos) << error;
  EXPECT_TRUE(r["project_open"].get<bool>());
  EXPECT_TRUE(r["wizard"]["session"].is_null());
  EXPECT_EQ(r["region"]["elements"], json({e}));
  EXPECT_TRUE(r["region"]["unsaved"].get<bool>());
  const json o = ReadJson(dir_ / "reopened.json");
  EXPECT_EQ(o["errors"].size(), 2u) << o["errors"].dump();
  EXPECT_EQ(o["region"]["elements"], json({e}));
  EXPECT_FALSE(o["region"]["unsaved"].get<bool>());
}

// Registering the open project again and accepting over its own file (the default) keeps what the
// engineer saved in it: the region comes back with the registered project.
TEST_F(AppGui, RegisteringTheOpenProjectAgainKeepsItsRegion) {
  const SiteClicks& clicks = site_.clicks;
  const std::string e = site_.windows[0].element;
  std::string script = "wait_idle\nlook_at_element " + e + "\nwait_frames 2\nregion_click " + e +
                       "\nkey ctrl+s\nwait_idle\nwizard again\nwait_idle\nlook_at_element " +
                       clicks.element + "\nwait_frames 2\n";
  script += CornerClicks(clicks);
  script += "wizard run\nwait_idle\nwizard accept\nwait_idle\ndump_state " +
            (dir_ / "again.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp(Q(project_), script, "again-region"), 0);
  const json a = ReadJson(dir_ / "again.json");
  ASSERT_TRUE(a["errors"].empty()) << a["errors"].dump();
  EXPECT_EQ(a["project"], project_.string());
  EXPECT_EQ(a["region"]["elements"], json({e}));
  const Result<ProjectData> after = LoadProject(project_);
  ASSERT_TRUE(after.ok()) << after.error().message;
  EXPECT_TRUE(after->registered);
  EXPECT_EQ(after->region, std::vector<std::string>({e}));
}

// A site whose SLAM map is truncated: the wizard says which file is wrong, and the window keeps
// running (it then opens the good project).
TEST_F(AppGui, RegisteringASiteWithABrokenMapIsAnErrorInTheWindow) {
  const fs::path site = dir_ / "broken-site";
  fs::copy(TINY_SITE, site, fs::copy_options::recursive);
  const fs::path images = site / "map" / "colmap" / "images.txt";
  std::string text;
  {
    std::ifstream in(images);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(images, std::ios::trunc) << text.substr(0, text.size() / 3) << "\n12 garbage";
  const std::string script = "wait_idle\nopen " + project_.string() + "\nwait_idle\ndump_state " +
                             (dir_ / "state.json").string() + "\nquit\n";
  ASSERT_EQ(RunApp("--register " + Q(site), script, "broken-map"), 0);
  const json j = ReadJson(dir_ / "state.json");
  ASSERT_FALSE(j["errors"].empty());
  EXPECT_NE(j["errors"][0].get<std::string>().find("images.txt"), std::string::npos)
      << j["errors"].dump();
  EXPECT_TRUE(j["project_open"].get<bool>());
  EXPECT_TRUE(j["wizard"]["session"].is_null());
}

// Each broken input: the app shows an error naming the problem, keeps running (it then opens
// the good project when asked) and exits 0 on quit.
struct Broken {
  const char* name;
  const char* expect;  // in the error
};

// Test names and failure messages show the case's name, not its bytes.
void PrintTo(const Broken& b, std::ostream* os) { *os << b.name; }

class AppGuiBroken : public AppGui, public ::testing::WithParamInterface<Broken> {};

TEST_P(AppGuiBroken, ShowsTheErrorAndKeepsRunning) {
  const std::string kind = GetParam().name;
  fs::path bad = dir_ / "bad.plumbline";
  std::string extra;  // script lines after opening the broken input
  if (kind == "MissingProject") {
    bad = dir_ / "no-such.plumbline";
  } else if (kind == "BrokenMap") {
    std::ofstream(bad) << "this is not a SQLite database, it only has the name of a project\n";
  } else {
    Result<ProjectData> project = LoadProject(project_);
    ASSERT_TRUE(project.ok()) << project.error().message;
    if (kind == "BrokenModel") {
      const fs::path model = dir_ / "model.glb";
      std::ofstream(model) << "glTF? no: a few bytes that no importer accepts";
      project->cad_model = model.string();
    } else {  // MissingImage: the project opens, its images are gone
      fs::create_directories(dir_ / "no-images");
      project->images_dir = (dir_ / "no-images").string();
      project->cad_model = fs::absolute(site_.cad_model).string();
      extra = "search " + site_.windows[0].element + "\nwait_idle\n";
    }
    ASSERT_TRUE(SaveProject(*project, bad).ok());
  }
  const std::string script = "wait_idle\n" + extra + "dump_state " +
                             (dir_ / "broken.json").string() + "\nopen " + project_.string() +
                             "\nwait_idle\ndump_state " + (dir_ / "recovered.json").string() +
                             "\nquit\n";
  ASSERT_EQ(RunApp(Q(bad), script, "broken"), 0);
  const json s = ReadJson(dir_ / "broken.json");
  ASSERT_FALSE(s["errors"].empty());
  const std::string error = s["errors"][0];
  EXPECT_NE(error.find(GetParam().expect), std::string::npos) << error;
  EXPECT_EQ(s["project_open"].get<bool>(), kind == "MissingImage");
  const json r = ReadJson(dir_ / "recovered.json");
  EXPECT_TRUE(r["project_open"].get<bool>()) << r["errors"].dump();
  EXPECT_EQ(r["project"], project_.string());
}

INSTANTIATE_TEST_SUITE_P(Cases, AppGuiBroken,
                         ::testing::Values(Broken{"MissingProject", "file not found"},
                                           Broken{"BrokenMap", "not a SQLite database"},
                                           Broken{"BrokenModel", "model.glb"},
                                           Broken{"MissingImage", "image not found"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace plumbline
