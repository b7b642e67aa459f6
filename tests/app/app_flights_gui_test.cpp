// Flights over time in the real plumbline-app under Xvfb (issue 17 item 5), driven by --script and
// checked through --dump-state and the framebuffer, on the tiny sequence's project of three flights
// (the ctest fixture cli_flights_setup, tests/cli/flights_setup.sh): the timeline lists the flights
// by date; Window states gives every window the state `plumbline history` gives it (the known
// answer, run here), colours the model by the chosen flight's states and lists the changes at it;
// a listed change selects its window and shows its best photo, with the window in every flight
// side by side; choosing another flight keeps the view and the window and shows that flight's
// views and changes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "plumbline/spatial/query.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "screen_of.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using app_test::ShadeDistance;
using nlohmann::json;

const fs::path kProject = fs::path(FLIGHTS_PROJECT_DIR) / "sequence.plumbline";
const char* const kDates[] = {"2026-03-02", "2026-04-06", "2026-05-11"};

std::string Q(const fs::path& p) { return std::string(1, '\'').append(p.string()).append(1, '\''); }

std::string Output(const std::string& cmd) {
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return {};
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

class AppFlightsGui : public ::testing::Test {
 protected:
  // The known answer: `plumbline history` of the same project.
  static void SetUpTestSuite() {
    const std::string out =
        Output(std::string(PLUMBLINE_CLI) + " history " + Q(kProject) + " --json --quiet");
    history_ = new json(json::parse(out, nullptr, false));
  }
  static void TearDownTestSuite() { delete history_; }

  void SetUp() override {
    ASSERT_FALSE(history_->is_discarded()) << "plumbline history failed on " << kProject;
    ASSERT_EQ((*history_)["flights"].size(), 3u);
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(SCRATCH_DIR) / t->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Runs the app on the project (read only: nothing here saves) with `script`; its exit status.
  int RunApp(const std::string& script, const std::string& tag) {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    const std::string cmd = "XDG_CONFIG_HOME=" + Q(dir_ / "config") +
                            " xvfb-run -a -s '-screen 0 1600x1000x24' " + PLUMBLINE_APP + " " +
                            Q(kProject) + " --script " + Q(script_file) + " > " +
                            Q(dir_ / (tag + ".log")) + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  json Dump(const std::string& name) {
    std::ifstream in(dir_ / (name + ".json"));
    EXPECT_TRUE(in) << name << ".json was not written; app log in " << dir_;
    json j;
    if (in) in >> j;
    return j;
  }
  std::string DumpLine(const std::string& name) const {
    return "dump_state " + (dir_ / (name + ".json")).string() + "\n";
  }
  std::string ShotLine(const std::string& name) const {
    return "screenshot " + (dir_ / (name + ".png")).string() + "\n";
  }
  // The history's changes at the flight of `date`, as (element, from, to).
  static std::vector<std::tuple<std::string, std::string, std::string>> ChangesAt(
      const std::string& date) {
    std::vector<std::tuple<std::string, std::string, std::string>> out;
    for (const json& w : (*history_)["windows"])
      for (const json& c : w["changes"])
        if (c["date"] == date) out.emplace_back(w["element"], c["from"], c["to"]);
    return out;
  }
  static std::vector<std::tuple<std::string, std::string, std::string>> ChangesIn(const json& d) {
    std::vector<std::tuple<std::string, std::string, std::string>> out;
    for (const json& c : d["flights"]["changes"])
      out.emplace_back(c["element"], c["from"], c["to"]);
    return out;
  }

  static json* history_;
  fs::path dir_;
};
json* AppFlightsGui::history_ = nullptr;

TEST_F(AppFlightsGui, StatesChangesThenAndNowAndAnotherFlight) {
  const std::string script = "wait_idle\n" + DumpLine("open") + "window_states\nwait_idle\n" +
                             "toggle points off\ntoggle frustums off\ntoggle edges off\n" +
                             DumpLine("states") + "flight_change 0\nwait_idle\nwait_frames 3\n" +
                             ShotLine("change") + DumpLine("change") + "flight " + kDates[1] +
                             "\nwait_idle\nwait_frames 3\n" + ShotLine("flight2") +
                             DumpLine("flight2") + "quit\n";
  ASSERT_EQ(RunApp(script, "flights"), 0) << "log in " << dir_;

  // The timeline: every flight by date, the latest chosen, places by day (35 and 70 days).
  const json open = Dump("open");
  ASSERT_TRUE(open["errors"].empty()) << open["errors"].dump();
  const json& f = open["flights"];
  ASSERT_EQ(f["flights"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f["flights"][i]["date"], kDates[i]);
    EXPECT_TRUE(f["flights"][i]["registered"].get<bool>());
  }
  EXPECT_NEAR(f["flights"][1]["timeline"].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(f["chosen_date"], kDates[2]);
  EXPECT_EQ(f["flights_open"], 3);
  EXPECT_TRUE(f["changes"].empty());  // nothing computed yet

  // Window states: each flight's states are the history's, and so are the changes at the latest.
  const json states = Dump("states");
  ASSERT_TRUE(states["errors"].empty()) << states["errors"].dump();
  const json& sf = states["flights"];
  ASSERT_EQ(sf["states"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const json& column = sf["states"][i];
    EXPECT_EQ(column["date"], kDates[i]);
    ASSERT_EQ(column["windows"].size(), (*history_)["windows"].size());
    for (std::size_t w = 0; w < column["windows"].size(); ++w) {
      EXPECT_EQ(column["windows"][w]["element"], (*history_)["windows"][w]["element"]);
      EXPECT_EQ(column["windows"][w]["state"], (*history_)["windows"][w]["states"][i]["state"])
          << kDates[i] << " " << column["windows"][w]["element"];
    }
  }
  EXPECT_TRUE(sf["colour_by_state"].get<bool>());
  EXPECT_TRUE(states["layers"]["states"].get<bool>());
  ASSERT_FALSE(ChangesAt(kDates[2]).empty())
      << "the tiny sequence widens a window at its last flight";
  EXPECT_EQ(ChangesIn(states), ChangesAt(kDates[2]));

  // A change chosen: its window selected, its best photo shown, the window in every flight.
  const json change = Dump("change");
  const json& first = states["flights"]["changes"][0];
  ASSERT_TRUE(change["selection"].is_object());
  EXPECT_EQ(change["selection"]["name"], first["element"]);
  EXPECT_EQ(change["shown_keyframe"]["id"], first["keyframe"]);
  const json& then_and_now = change["flights"]["then_and_now"];
  ASSERT_EQ(then_and_now.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const json& t = then_and_now[i];
    EXPECT_EQ(t["date"], kDates[i]);
    EXPECT_NE(t["image"].get<std::string>().find(kDates[i]), std::string::npos) << t.dump();
    EXPECT_TRUE(t["ready"].get<bool>()) << t.dump();
    int found = 0;
    for (const json& w : sf["states"][i]["windows"])
      if (w["element"] == first["element"]) {
        EXPECT_EQ(t["state"], w["state"]);
        ++found;
      }
    EXPECT_EQ(found, 1) << kDates[i];
  }
  // On the screen, the other windows the flight saw show a shade of their state's colour at their
  // face centre (the selected one is drawn in the selection's orange).
  auto db = SpatialDatabase::Open(kProject);
  ASSERT_TRUE(db.ok()) << db.error().message;
  const cv::Mat shot = cv::imread((dir_ / "change.png").string());
  ASSERT_FALSE(shot.empty());
  int checked = 0;
  for (const json& c : sf["colours"]) {
    if (c["state"] == "not seen" || c["name"] == first["element"]) continue;
    const std::optional<std::size_t> e = (*db)->cad().FindElement(c["name"]);
    ASSERT_TRUE(e.has_value()) << c["name"];
    const Eigen::Vector2d at =
        app_test::ScreenOf(change["view_camera"], OutwardFace(**db, static_cast<int>(*e)).centre);
    EXPECT_LT(ShadeDistance(shot, at, c["rgb"]), 12.0) << c["name"] << " at " << at.transpose();
    ++checked;
  }
  EXPECT_GE(checked, 3);

  // Another flight: the same window and view, that flight's views and changes.
  const json second = Dump("flight2");
  ASSERT_TRUE(second["errors"].empty()) << second["errors"].dump();
  EXPECT_EQ(second["flights"]["chosen_date"], kDates[1]);
  EXPECT_EQ(second["selection"]["name"], first["element"]);
  EXPECT_EQ(second["view_camera"]["eye"], change["view_camera"]["eye"]);
  ASSERT_FALSE(second["selection"]["ranked_views"].empty());
  EXPECT_NE(second["shown_keyframe"]["image"].get<std::string>().find(kDates[1]),
            std::string::npos);
  EXPECT_EQ(second["flights"]["states"].size(), 3u);  // kept, not computed again
  ASSERT_FALSE(ChangesAt(kDates[1]).empty()) << "the tiny sequence glazes and frames at 2026-04-06";
  EXPECT_EQ(ChangesIn(second), ChangesAt(kDates[1]));
}

// A flight the project does not have: an error in the window, the flight shown stays.
TEST_F(AppFlightsGui, AFlightThatIsNotThereIsAnErrorAndNothingChanges) {
  ASSERT_EQ(
      RunApp("wait_idle\nflight 2027-01-01\nwait_idle\n" + DumpLine("after") + "quit\n", "missing"),
      0);
  const json d = Dump("after");
  ASSERT_EQ(d["errors"].size(), 1u);
  EXPECT_NE(d["errors"][0].get<std::string>().find("no flight '2027-01-01'"), std::string::npos)
      << d["errors"][0];
  EXPECT_EQ(d["flights"]["chosen_date"], kDates[2]);
}

}  // namespace
}  // namespace plumbline
