// The window as a writer (issue 15, docs/reliability.md): its measurement save killed with SIGKILL
// at points spread over the write leaves the old or the new project, never a mixture; a window
// holding an unsaved measurement while `plumbline planes` saves the file keeps both; two windows
// on one file both keep their measurements. The real plumbline-app under Xvfb, driven by --script
// (wait_file lets the test decide when a window saves).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "project_dump.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::DumpTables;

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  json j;
  if (in) in >> j;
  return j;
}

bool WaitForFile(const fs::path& file, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    std::error_code ec;
    if (fs::exists(file, ec)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

class AppWriters : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(SCRATCH_DIR) / (std::string("writers-") + t->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Result<Site> site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
    old_ = dir_ / "old.plumbline";
    project_ = dir_ / "tiny.plumbline";
    Result<ProjectData> original = LoadProject(TINY_PROJECT);
    ASSERT_TRUE(original.ok()) << original.error().message;
    RebaseInputPaths(*original, TINY_PROJECT, old_);
    ASSERT_TRUE(SaveProject(*original, old_).ok());
    Reset();
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  void Reset() { fs::copy_file(old_, project_, fs::copy_options::overwrite_existing); }

  // The shell command that runs the app on the project with `script` (the app's output to
  // tag.log); the env assignment `env` goes before it.
  std::string AppCommand(const std::string& script, const std::string& tag,
                         const std::string& env = "") {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    return "XDG_CONFIG_HOME=" + Q(dir_ / "config") + " " + env + " " + PLUMBLINE_APP + " " +
           Q(project_) + " --script " + Q(script_file) + " > " + Q(dir_ / (tag + ".log")) + " 2>&1";
  }
  // Runs `commands` (one shell line each, at the same time) under one Xvfb; the exit status of
  // each (137 for SIGKILL) is written to status-I. Returns xvfb-run's status.
  int UnderXvfb(const std::vector<std::string>& commands) {
    std::string line;
    for (std::size_t i = 0; i < commands.size(); ++i) {
      fs::remove(dir_ / ("status-" + std::to_string(i)));
      line +=
          "(" + commands[i] + "; echo $? > " + Q(dir_ / ("status-" + std::to_string(i))) + ") & ";
    }
    line += "wait";
    const fs::path sh = dir_ / "run.sh";
    std::ofstream(sh) << line << "\n";
    return std::system(("xvfb-run -a -s '-screen 0 1600x1000x24' sh " + Q(sh)).c_str());
  }

  // The script lines that measure the first window some keyframe sees whole from its top-left
  // to its top-right corner (or bottom-left with `height`) in the keyframe the app shows for it,
  // learnt by a first run.
  std::string MeasureScript(bool height) {
    int w = -1;
    for (std::size_t i = 0; i < site_.windows.size() && w < 0; ++i)
      for (std::size_t k = 0; k < site_.keyframes.size() && w < 0; ++k)
        if (SeesWhole(static_cast<int>(k), static_cast<int>(i))) w = static_cast<int>(i);
    EXPECT_GE(w, 0);
    if (w < 0) return "";
    const SiteWindowTruth& window = site_.windows[w];
    const std::string search = "wait_idle\nsearch " + window.element + "\nwait_idle\n";
    std::system(("xvfb-run -a -s '-screen 0 1600x1000x24' sh -c " +
                 Q(AppCommand(search + "dump_state " + (dir_ / "shown.json").string() + "\nquit\n",
                              "shown")))
                    .c_str());
    const json shown = ReadJson(dir_ / "shown.json");
    EXPECT_FALSE(shown["shown_keyframe"].is_null()) << ReadText(dir_ / "shown.log");
    if (shown["shown_keyframe"].is_null()) return "";
    const int k = shown["shown_keyframe"]["index"].get<int>();
    const Eigen::Vector2d a = Pixel(k, window.asbuilt_corners[0]);
    const Eigen::Vector2d b = Pixel(k, window.asbuilt_corners[height ? 3 : 1]);
    char clicks[200];
    std::snprintf(clicks, sizeof clicks, "click_image %.6f %.6f\nclick_image %.6f %.6f\n", a.x(),
                  a.y(), b.x(), b.y());
    return search + "mode measure\n" + clicks;
  }
  bool SeesWhole(int k, int w) const {
    for (const Eigen::Vector3d& c : site_.windows[w].asbuilt_corners) {
      const std::optional<Eigen::Vector2d> px =
          site_.camera.Project(site_.keyframes[k].cam_from_cad * c);
      if (!px || px->x() < 20 || px->y() < 20 || px->x() > site_.camera.width - 21 ||
          px->y() > site_.camera.height - 21)
        return false;
    }
    return true;
  }
  Eigen::Vector2d Pixel(int k, const Eigen::Vector3d& p_in_cad) const {
    return *site_.camera.Project(site_.keyframes[k].cam_from_cad * p_in_cad);
  }

  fs::path dir_, old_, project_;
  Site site_;
};

// SIGKILL at 20 points spread over the window's save and at each of its last eight steps (the
// stages from the stamp to the folder's sync).
TEST_F(AppWriters, AMeasurementSaveKilledAnywhereLeavesTheOldOrTheNewProject) {
  const std::string measure = MeasureScript(/*height=*/false);
  ASSERT_FALSE(measure.empty());
  const std::string script = measure + "key ctrl+s\nwait_idle\nquit\n";
  const std::string old_dump = DumpTables(old_);
  ASSERT_EQ(UnderXvfb({AppCommand(script, "count", "PLUMBLINE_KILL_SAVE_AT=count")}), 0);
  const std::string new_dump = DumpTables(project_);
  ASSERT_EQ(LoadProject(project_)->measurements.size(), 1u) << ReadText(dir_ / "count.log");
  ASSERT_NE(new_dump, old_dump);
  const long long steps = test::SaveStepsIn(ReadText(dir_ / "count.log"));
  ASSERT_GE(steps, 20) << ReadText(dir_ / "count.log");

  const std::set<long long> chosen = test::KillSteps(steps, 20);
  int old_content = 0, new_content = 0;
  for (const long long step : chosen) {
    Reset();
    UnderXvfb({AppCommand(script, "kill", "PLUMBLINE_KILL_SAVE_AT=" + std::to_string(step))});
    const std::string what =
        "window killed at save step " + std::to_string(step) + " of " + std::to_string(steps);
    EXPECT_EQ(ReadText(dir_ / "status-0"), "137\n")
        << what << ": not killed: " << ReadText(dir_ / "kill.log");
    const Result<ProjectData> loaded = LoadProject(project_);
    ASSERT_TRUE(loaded.ok()) << what << ": " << loaded.error().message;
    const std::string dump = DumpTables(project_);
    if (dump == old_dump) {
      ++old_content;
    } else if (dump == new_dump) {
      ++new_content;
    } else {
      ADD_FAILURE() << what << ": neither the old nor the new content";
    }
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".saving-"), std::string::npos)
          << what << ": left " << e.path();
  }
  std::printf("kill sweep window save: %zu kills (%lld save steps); old content %d, new %d\n",
              chosen.size(), steps, old_content, new_content);
  EXPECT_EQ(old_content + new_content, static_cast<int>(chosen.size()));
  EXPECT_EQ(new_content, 2);  // killed after the rename, and after the folder's sync
}

// The window holds an unsaved measurement while `plumbline planes` fits planes with another
// threshold and saves; then the window saves: the file has the CLI's planes and the measurement.
TEST_F(AppWriters, AWindowsUnsavedMeasurementAndPlanesSavedMeanwhileBothSurvive) {
  const std::string measure = MeasureScript(/*height=*/false);
  ASSERT_FALSE(measure.empty());
  const fs::path ready = dir_ / "ready.json", go = dir_ / "go", saved = dir_ / "saved.json";
  const std::string script = measure + "dump_state " + ready.string() + "\nwait_file " +
                             go.string() + "\nkey ctrl+s\nwait_idle\ndump_state " + saved.string() +
                             "\nwait_idle\nquit\n";
  // The planes the CLI fits, on a copy, to compare with.
  const fs::path reference = dir_ / "reference.plumbline";
  fs::copy_file(old_, reference);
  ASSERT_EQ(std::system((std::string(PLUMBLINE_BIN) + " planes " + Q(reference) +
                         " --threshold 0.06 > /dev/null")
                            .c_str()),
            0);
  const std::size_t old_planes = LoadProject(old_)->planes.size();
  const std::size_t cli_planes = LoadProject(reference)->planes.size();

  std::thread cli([&] {
    if (!WaitForFile(ready, 240)) return;
    const std::string planes = std::string(PLUMBLINE_BIN) + " planes " + Q(project_) +
                               " --threshold 0.06 > " + Q(dir_ / "planes.log") + " 2>&1";
    std::system(planes.c_str());
    std::ofstream(go) << "go";
  });
  UnderXvfb({AppCommand(script, "window")});
  cli.join();
  const json before = ReadJson(ready), after = ReadJson(saved);
  ASSERT_EQ(before["measurements"].size(), 1u) << ReadText(dir_ / "window.log");
  EXPECT_TRUE(before["measurements_unsaved"].get<bool>());
  EXPECT_FALSE(after["measurements_unsaved"].get<bool>()) << after["errors"].dump();
  EXPECT_NE(after["status"].get<std::string>().find("another program had saved it"),
            std::string::npos)
      << after["status"];
  const Result<ProjectData> now = LoadProject(project_);
  ASSERT_TRUE(now.ok()) << now.error().message;
  ASSERT_EQ(now->measurements.size(), 1u);
  EXPECT_EQ(now->measurements[0].distance_m, before["measurements"][0]["distance_m"].get<double>());
  const Result<ProjectData> cli_fit = LoadProject(reference);
  EXPECT_EQ(now->planes.size(), cli_planes);
  EXPECT_EQ(now->point_plane, cli_fit->point_plane);  // the CLI's planes, not the window's old ones
  EXPECT_NE(DumpTables(project_).find("[planes]"), std::string::npos);
  std::printf(
      "window + planes: %zu planes before, %zu fitted by the CLI meanwhile, kept; the "
      "window's measurement kept\n",
      old_planes, cli_planes);
}

// Two windows on one file each measure (a width, a height); the first saves, then the second:
// the file keeps both measurements.
TEST_F(AppWriters, TwoWindowsOnOneFileKeepBothMeasurements) {
  const std::string width = MeasureScript(false), height = MeasureScript(true);
  ASSERT_FALSE(width.empty() || height.empty());
  const auto script = [&](const std::string& measure, const std::string& name) {
    return measure + "dump_state " + (dir_ / (name + "-ready.json")).string() + "\nwait_file " +
           (dir_ / (name + "-go")).string() + "\nkey ctrl+s\nwait_idle\ndump_state " +
           (dir_ / (name + "-saved.json")).string() + "\nquit\n";
  };
  std::thread conductor([&] {
    if (!WaitForFile(dir_ / "a-ready.json", 240) || !WaitForFile(dir_ / "b-ready.json", 240))
      return;
    std::ofstream(dir_ / "a-go") << "go";
    if (!WaitForFile(dir_ / "a-saved.json", 240)) return;
    std::ofstream(dir_ / "b-go") << "go";
  });
  UnderXvfb({AppCommand(script(width, "a"), "a"), AppCommand(script(height, "b"), "b")});
  conductor.join();
  const json a = ReadJson(dir_ / "a-saved.json"), b_ready = ReadJson(dir_ / "b-ready.json"),
             b = ReadJson(dir_ / "b-saved.json");
  ASSERT_EQ(a["measurements"].size(), 1u) << ReadText(dir_ / "a.log");
  ASSERT_EQ(b_ready["measurements"].size(), 1u) << ReadText(dir_ / "b.log");
  // The second window merged its measurement into the first one's save and opened the file again:
  // it now shows both.
  EXPECT_FALSE(b["measurements_unsaved"].get<bool>()) << b["errors"].dump();
  EXPECT_EQ(b["measurements"].size(), 2u);
  EXPECT_NE(b["status"].get<std::string>().find("another program had saved it"), std::string::npos)
      << b["status"];
  const Result<ProjectData> now = LoadProject(project_);
  ASSERT_TRUE(now.ok()) << now.error().message;
  ASSERT_EQ(now->measurements.size(), 2u);
  EXPECT_EQ(now->measurements[0].distance_m, a["measurements"][0]["distance_m"].get<double>());
  EXPECT_EQ(now->measurements[1].distance_m,
            b_ready["measurements"][0]["distance_m"].get<double>());
  EXPECT_NE(now->measurements[0].id, now->measurements[1].id);
}

}  // namespace
}  // namespace plumbline
