// Saves that survive a kill (issue 15, docs/reliability.md): the real `plumbline` is killed with
// SIGKILL at points spread over its save (the save's own step counter, PLUMBLINE_KILL_SAVE_AT,
// src/project/save_steps.hpp) and at times spread over its whole run; after every kill the
// project opens and holds exactly the old or exactly the new content, table by table, and
// opening it removed what the killed save left beside it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "plumbline/project/project.hpp"
#include "project_dump.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using test::DumpTables;

// Starts `plumbline args...`, its output to `log`; with kill_at set, as PLUMBLINE_KILL_SAVE_AT.
pid_t Start(const std::vector<std::string>& args, const std::string& kill_at, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (!kill_at.empty()) ::setenv("PLUMBLINE_KILL_SAVE_AT", kill_at.c_str(), 1);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  std::vector<char*> argv{const_cast<char*>(PLUMBLINE_BIN)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(PLUMBLINE_BIN, argv.data());
  ::_exit(127);
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Entries beside the project that a save leaves while it runs.
std::vector<std::string> SaveLeftovers(const fs::path& project) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(project.parent_path()))
    if (e.path().filename().string().rfind(project.filename().string() + ".saving-", 0) == 0)
      found.push_back(e.path().filename().string());
  return found;
}

struct Sweep {
  int kills = 0, old_content = 0, new_content = 0, finished = 0;
};

// One writer's kill sweep: `old_file` is the project before, `args` (with PROJECT for the
// project's path) the command that changes it.
class KillSweep : public ::testing::Test {
 protected:
  void Prepare(const fs::path& old_file, const std::vector<std::string>& args) {
    dir_ = old_file.parent_path();
    old_ = old_file;
    project_ = dir_ / "project.plumbline";
    args_ = args;
    for (std::string& a : args_)
      if (a == "PROJECT") a = project_.string();
    old_dump_ = DumpTables(old_);
    Reset();
    const int status = Wait(Start(args_, "count", dir_ / "count.log"));
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadText(dir_ / "count.log");
    new_dump_ = DumpTables(project_);
    ASSERT_NE(new_dump_, old_dump_) << "the command changes nothing: the sweep would prove nothing";
    steps_ = test::SaveStepsIn(ReadText(dir_ / "count.log"));
    ASSERT_GT(steps_, 0) << ReadText(dir_ / "count.log");
  }
  void Reset() { fs::copy_file(old_, project_, fs::copy_options::overwrite_existing); }

  // After a kill (or a finish): the project opens, holds the old or the new tables, and opening
  // it removed the killed save's temporary file and journal.
  void Check(Sweep& sweep, const std::string& what) {
    const Result<ProjectData> loaded = LoadProject(project_);
    ASSERT_TRUE(loaded.ok()) << what << ": " << loaded.error().message;
    const std::string dump = DumpTables(project_);
    if (dump == old_dump_) {
      ++sweep.old_content;
    } else if (dump == new_dump_) {
      ++sweep.new_content;
    } else {
      ADD_FAILURE() << what << ": the project holds neither the old nor the new content";
    }
    EXPECT_TRUE(SaveLeftovers(project_).empty()) << what << ": " << SaveLeftovers(project_)[0];
  }

  // SIGKILL at `points` save steps spread from the first to the last and at each stage after the
  // tables (test::KillSteps).
  Sweep AtSaveSteps(int points) {
    Sweep sweep;
    EXPECT_GE(steps_, points) << "fewer save steps than kill points";
    for (const long long step : test::KillSteps(steps_, points)) {
      Reset();
      const int status = Wait(Start(args_, std::to_string(step), dir_ / "kill.log"));
      const std::string what =
          "killed at save step " + std::to_string(step) + " of " + std::to_string(steps_);
      EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
          << what << ": not killed: " << ReadText(dir_ / "kill.log");
      ++sweep.kills;
      Check(sweep, what);
    }
    return sweep;
  }

  // SIGKILL from outside at `points` times spread over a whole run (the command's own wall time,
  // measured first), as a user or the system would.
  Sweep AtTimes(int points) {
    Reset();
    const auto start = std::chrono::steady_clock::now();
    Wait(Start(args_, "", dir_ / "timed.log"));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Sweep sweep;
    for (int i = 0; i < points; ++i) {
      Reset();
      const pid_t pid = Start(args_, "", dir_ / "timed.log");
      std::this_thread::sleep_for(std::chrono::duration<double>(seconds * (i + 0.5) / points));
      ::kill(pid, SIGKILL);
      const int status = Wait(pid);
      if (WIFSIGNALED(status)) {
        ++sweep.kills;
      } else {
        ++sweep.finished;
      }
      Check(sweep, "killed after " + std::to_string(seconds * (i + 0.5) / points) + " s");
    }
    return sweep;
  }

  void Report(const char* writer, const char* how, const Sweep& s) const {
    std::printf(
        "kill sweep %s, %s: %d kills (%lld save steps), %d runs finished first; "
        "old content %d, new content %d\n",
        writer, how, s.kills, steps_, s.finished, s.old_content, s.new_content);
  }

  fs::path dir_, old_, project_;
  std::vector<std::string> args_;
  std::string old_dump_, new_dump_;
  long long steps_ = 0;
};

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::path(SCRATCH_DIR) / ("kill-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The tiny site registered (by the real CLI), its planes fitted at `threshold` (none if empty).
fs::path RegisteredTiny(const fs::path& dir, const std::string& threshold) {
  const fs::path file = dir / "old.plumbline";
  EXPECT_EQ(Wait(Start({"register", TINY_SITE, "--out", file.string()}, "", dir / "setup.log")), 0)
      << ReadText(dir / "setup.log");
  if (!threshold.empty())
    EXPECT_EQ(
        Wait(Start({"planes", file.string(), "--threshold", threshold}, "", dir / "setup.log")), 0)
        << ReadText(dir / "setup.log");
  return file;
}

TEST_F(KillSweep, PlanesSurvivesKillsAtSaveStepsAndTimes) {
  const fs::path dir = Scratch("planes");
  Prepare(RegisteredTiny(dir, "0.02"), {"planes", "PROJECT", "--threshold", "0.06"});
  const Sweep steps = AtSaveSteps(50);
  Report("planes", "save steps", steps);
  EXPECT_GE(steps.kills, 50);
  EXPECT_EQ(steps.old_content + steps.new_content, steps.kills);
  EXPECT_GT(steps.old_content, 0);
  EXPECT_EQ(steps.new_content, 2);  // killed after the rename, and after the folder's sync
  const Sweep timed = AtTimes(20);
  Report("planes", "timed", timed);
  EXPECT_EQ(timed.old_content + timed.new_content, 20);
  EXPECT_GT(timed.kills, 0);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST_F(KillSweep, RegisterSurvivesKillsAtSaveSteps) {
  const fs::path dir = Scratch("register");
  // A registered project with planes, registered again over itself by the paper's method.
  Prepare(RegisteredTiny(dir, "0.02"),
          {"register", TINY_SITE, "--out", "PROJECT", "--method", "paper", "--no-check"});
  const Sweep steps = AtSaveSteps(50);
  Report("register", "save steps", steps);
  EXPECT_GE(steps.kills, 50);
  EXPECT_EQ(steps.old_content + steps.new_content, steps.kills);
  EXPECT_GT(steps.old_content, 0);
  EXPECT_EQ(steps.new_content, 2);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace plumbline
