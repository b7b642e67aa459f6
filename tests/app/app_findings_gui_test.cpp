// Findings in the real plumbline-app under Xvfb (issue 14 items 2 and 4), driven by --script and
// checked through --dump-state, the framebuffer and the files written. On the tiny site's
// registered project: Inspect all colours each window as InspectWindows (run here too, the known
// answer) classes it, the colour is on the screen where the window is, the element browser
// filters and searches, a window's figures are the inspection's; Export BCF and Report write
// <project>-report beside the project, the exported .bcfzip opens again, and choosing a topic
// selects its element (its ranked photos shown) and puts the view at its camera (BCF -> CAD
// frame). The shared BCF 2.1 example opens through File > Open's browser (a folder) and says that
// its GUIDs are not in this model; a damaged file and a BCF without topics are errors in the
// window, never a crash. A screenshot of the inspected model is kept as docs/app-inspect-all.png's
// source in SCRATCH_DIR.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "plumbline/bcf/bcf.hpp"
#include "plumbline/cad/ifc_text.hpp"
#include "plumbline/metric/inspect.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/spatial/query.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "screen_of.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Q(const fs::path& p) { return std::string(1, '\'').append(p.string()).append(1, '\''); }

double Worst(const WindowInspection& w) {
  return std::max(std::abs(w.deviation_width_m), std::abs(w.deviation_height_m));
}

// The known answer: the tiny project inspected here, at a tolerance between two measured windows'
// deviations (the widest gap), so that some windows are within and some over.
struct Truth {
  std::unique_ptr<SpatialDatabase> db;
  double tolerance_m = 0.02;
  InspectionReport report;
  std::string over, within;  // a flagged and a within-tolerance window
};

Truth* MakeTruth() {
  auto db = SpatialDatabase::Open(TINY_PROJECT);
  if (!db.ok()) return nullptr;
  auto truth = new Truth;
  truth->db = std::move(*db);
  const InspectionReport first = InspectWindows(*truth->db);
  std::vector<double> worst;
  for (const WindowInspection& w : first.windows)
    if (w.measured) worst.push_back(Worst(w));
  std::sort(worst.begin(), worst.end());
  double gap = 0;
  for (std::size_t i = 1; i < worst.size(); ++i)
    if (worst[i] - worst[i - 1] > gap) {
      gap = worst[i] - worst[i - 1];
      truth->tolerance_m = 0.5 * (worst[i] + worst[i - 1]);
    }
  InspectOptions o;
  o.tolerance_m = truth->tolerance_m;
  truth->report = InspectWindows(*truth->db, o);
  for (const WindowInspection& w : truth->report.windows) {
    if (w.measured && w.flagged && truth->over.empty()) truth->over = w.element;
    if (w.measured && !w.flagged && truth->within.empty()) truth->within = w.element;
  }
  return truth;
}

class AppFindingsGui : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { truth_ = MakeTruth(); }
  static void TearDownTestSuite() { delete truth_; }

  void SetUp() override {
    ASSERT_NE(truth_, nullptr) << "cannot open " << TINY_PROJECT;
    ASSERT_TRUE(truth_->report.ok) << truth_->report.error;
    ASSERT_FALSE(truth_->over.empty()) << "no window over the tolerance";
    ASSERT_FALSE(truth_->within.empty()) << "no window within the tolerance";
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(SCRATCH_DIR) / t->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A copy, so that the report folder is written beside it, in the test's own folder.
    project_ = dir_ / "tiny.plumbline";
    Result<ProjectData> original = LoadProject(TINY_PROJECT);
    ASSERT_TRUE(original.ok()) << original.error().message;
    RebaseInputPaths(*original, TINY_PROJECT, project_);
    ASSERT_TRUE(SaveProject(*original, project_).ok());
  }

  // Runs the app on the project copy with `script`; its exit status (-1 when it did not exit).
  int RunApp(const std::string& script, const std::string& tag) {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    const std::string cmd = "XDG_CONFIG_HOME=" + Q(dir_ / "config") +
                            " xvfb-run -a -s '-screen 0 1600x1000x24' " + PLUMBLINE_APP + " " +
                            Q(project_) + " --script " + Q(script_file) + " > " +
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
  std::string InspectLine() const {
    char line[64];
    std::snprintf(line, sizeof(line), "inspect_all %.9f\nwait_idle\n", truth_->tolerance_m);
    return std::string("wait_idle\n") + line;
  }
  const WindowInspection& Window(const std::string& name) const {
    for (const WindowInspection& w : truth_->report.windows)
      if (w.element == name) return w;
    throw std::runtime_error("no window " + name);
  }

  static Truth* truth_;
  fs::path dir_, project_;
};
Truth* AppFindingsGui::truth_ = nullptr;

using app_test::ScreenOf;
using app_test::ShadeDistance;

Eigen::Vector3d Vec(const json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

TEST_F(AppFindingsGui, InspectAllColoursEachWindowByItsDeviation) {
  const std::string over = truth_->over, within = truth_->within;
  const std::string part = within.substr(within.size() / 3, 6);
  std::string lower = part;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  const std::string script =
      DumpLine("before") + InspectLine() +
      "toggle points off\ntoggle frustums off\ntoggle edges off\n" + DumpLine("inspected") +
      "look_at_element " + over + "\nwait_frames 3\nscreenshot " + (dir_ / "over.png").string() +
      "\n" + DumpLine("over") + "look_at_element " + within + "\nwait_frames 3\nscreenshot " +
      (dir_ / "within.png").string() + "\n" + DumpLine("within") + "elements_filter flagged\n" +
      DumpLine("flagged") + "elements_clear\nelements_search " + lower + "\n" + DumpLine("search") +
      "elements_clear\nelements_filter flagged\n" + "elements_choose " + over +
      "\nwait_idle\nkey f\nwait_frames 3\nscreenshot " + (dir_ / "inspect-all.png").string() +
      "\n" + DumpLine("chosen") + "quit\n";
  ASSERT_EQ(RunApp(script, "inspect"), 0);
  EXPECT_FALSE(Dump("before")["inspection"]["has_report"].get<bool>());
  const json s = Dump("inspected");
  ASSERT_TRUE(s["errors"].empty()) << s["errors"].dump();
  const json& in = s["inspection"];
  ASSERT_TRUE(in["has_report"].get<bool>()) << in.dump();
  const InspectionReport& r = truth_->report;
  EXPECT_EQ(in["windows"], r.windows.size());
  EXPECT_EQ(in["measured"], r.measured);
  EXPECT_EQ(in["flagged"], r.flagged);
  EXPECT_EQ(in["legend"]["over"], r.flagged);
  EXPECT_EQ(in["legend"]["within"], r.measured - r.flagged);
  EXPECT_EQ(in["legend"]["not_measured"], static_cast<int>(r.windows.size()) - r.measured);
  EXPECT_TRUE(in["legend"]["shown"].get<bool>());
  ASSERT_EQ(in["colours"].size(), r.windows.size());
  for (std::size_t i = 0; i < r.windows.size(); ++i) {
    const WindowInspection& w = r.windows[i];
    const json& c = in["colours"][i];
    EXPECT_EQ(c["name"], w.element);
    EXPECT_GE(c["element"].get<int>(), 0) << w.element;
    EXPECT_EQ(c["class"], !w.measured ? "not_measured" : w.flagged ? "over" : "within");
    if (w.measured) EXPECT_NEAR(c["deviation_m"].get<double>(), Worst(w), 1e-12);
  }
  // On the screen: each window, looked at, shows a shade of its colour at its face centre.
  for (const auto& [name, tag] : {std::pair{over, "over"}, std::pair{within, "within"}}) {
    const json d = Dump(tag);
    const cv::Mat shot = cv::imread((dir_ / (std::string(tag) + ".png")).string());
    ASSERT_FALSE(shot.empty()) << tag;
    const std::optional<std::size_t> e = truth_->db->cad().FindElement(name);
    ASSERT_TRUE(e.has_value());
    const Eigen::Vector3d centre = OutwardFace(*truth_->db, static_cast<int>(*e)).centre;
    const Eigen::Vector2d at = ScreenOf(d["view_camera"], centre);
    json rgb;
    for (const json& c : in["colours"])
      if (c["name"] == name) rgb = c["rgb"];
    ASSERT_FALSE(rgb.is_null()) << name;
    EXPECT_LT(ShadeDistance(shot, at, rgb), 12.0) << tag << " at " << at.transpose();
  }
  // The browser: the flagged filter lists exactly the flagged windows; the search any part.
  const json flagged_dump = Dump("flagged"), search_dump = Dump("search");
  std::vector<std::string> listed;
  for (const json& g : flagged_dump["elements"]["groups"])
    for (const json& n : g["elements"]) listed.push_back(n.get<std::string>());
  std::vector<std::string> flagged;
  for (const WindowInspection& w : r.windows)
    if (w.flagged) flagged.push_back(w.element);
  std::sort(listed.begin(), listed.end());
  std::sort(flagged.begin(), flagged.end());
  EXPECT_EQ(listed, flagged);
  bool found = false;
  for (const json& g : search_dump["elements"]["groups"])
    for (const json& n : g["elements"]) {
      EXPECT_NE(n.get<std::string>().find(part), std::string::npos) << n;
      found = found || n == within;
    }
  EXPECT_TRUE(found) << "'" << lower << "' did not find " << within;
  // Choosing one selects it (its ranked photos) and shows the inspection's figures.
  const json chosen = Dump("chosen");
  ASSERT_FALSE(chosen["selection"].is_null());
  EXPECT_EQ(chosen["selection"]["name"], over);
  EXPECT_FALSE(chosen["selection"]["ranked_views"].empty());
  const json& fig = chosen["inspection"]["selected"];
  ASSERT_FALSE(fig.is_null());
  const WindowInspection& w = Window(over);
  EXPECT_EQ(fig["class"], "over");
  EXPECT_DOUBLE_EQ(fig["deviation_m"][0].get<double>(), w.deviation_width_m);
  EXPECT_DOUBLE_EQ(fig["deviation_m"][1].get<double>(), w.deviation_height_m);
  EXPECT_DOUBLE_EQ(fig["sigma_m"][0].get<double>(), w.sigma_width_m);
  EXPECT_DOUBLE_EQ(fig["design_m"][0].get<double>(), w.design_width_m);
}

TEST_F(AppFindingsGui, ExportsBcfAndReportThenTheBcfOpensAtItsTopicsCamera) {
  const fs::path report_dir = dir_ / "tiny-report", bcf = report_dir / "tiny.bcfzip";
  const std::string script = InspectLine() + "export_bcf all\nwait_idle\nexport_report\n" +
                             "wait_idle\n" + DumpLine("exported") + "drop " + bcf.string() +
                             "\nwait_idle\nbcf_topic 0\nwait_idle\nwait_frames 3\nscreenshot " +
                             (dir_ / "topic.png").string() + "\n" + DumpLine("topic") + "quit\n";
  ASSERT_EQ(RunApp(script, "export"), 0);
  const json e = Dump("exported");
  ASSERT_TRUE(e["errors"].empty()) << e["errors"].dump();
  EXPECT_EQ(e["inspection"]["export_folder"], report_dir.string());
  EXPECT_EQ(e["inspection"]["bcf_written"], bcf.string());
  EXPECT_NE(e["inspection"]["export_message"].get<std::string>().find("index.html"),
            std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(bcf));
  EXPECT_TRUE(fs::is_regular_file(report_dir / "index.html"));
  EXPECT_TRUE(fs::is_regular_file(report_dir / "windows.csv"));
  Result<BcfArchive> archive = ReadBcf(bcf);
  ASSERT_TRUE(archive.ok()) << archive.error().message;
  ASSERT_EQ(static_cast<int>(archive->topics.size()), truth_->report.measured);  // "all"
  const BcfViewpoint& v = archive->topics[0].viewpoints.at(0);
  ASSERT_TRUE(v.camera.has_value());
  ASSERT_FALSE(v.selection.empty());

  const json t = Dump("topic");
  ASSERT_TRUE(t["errors"].empty()) << t["errors"].dump();
  EXPECT_EQ(t["bcf"]["path"], bcf.string());
  EXPECT_EQ(t["bcf"]["topics"].size(), archive->topics.size());
  EXPECT_EQ(t["bcf"]["chosen"], 0);
  EXPECT_EQ(t["bcf"]["message"], "");
  // The element of the viewpoint's IfcGuid, selected as a click does: its photos shown.
  ASSERT_FALSE(t["selection"].is_null());
  EXPECT_EQ(t["selection"]["guid"], v.selection[0]);
  ASSERT_FALSE(t["selection"]["ranked_views"].empty());
  EXPECT_EQ(t["shown_keyframe"]["id"], t["selection"]["ranked_views"][0]["keyframe"]);
  // The view camera is the topic's camera, taken from IFC coordinates into the CAD frame.
  const Eigen::Matrix3d cad_from_ifc = IfcFromCad(truth_->db->cad()).transpose();
  const json& cam = t["view_camera"];
  const Eigen::Vector3d eye = Vec(cam["eye"]), target = Vec(cam["target"]);
  EXPECT_LT((eye - cad_from_ifc * v.camera->viewpoint).norm(), 1e-6) << eye.transpose();
  EXPECT_LT(((target - eye).normalized() - cad_from_ifc * v.camera->direction.normalized()).norm(),
            1e-6);
  EXPECT_NEAR(cam["fov_y_rad"].get<double>(), v.camera->field_of_view_deg * M_PI / 180, 1e-9);
}

TEST_F(AppFindingsGui, OtherToolsBcfOpensThroughFileOpenAndBrokenFilesAreMessages) {
  const fs::path examples = PLUMBLINE_SHARED_DIR "/data/bcf/examples";
  std::ofstream(dir_ / "broken.bcfzip") << "PK\x03\x04 not a zip at all";
  fs::create_directories(dir_ / "empty");
  fs::copy_file(examples / "2.1-component-selection/bcf.version", dir_ / "empty/bcf.version");
  const std::string script =
      "wait_idle\nbrowse open " + examples.string() + "\nbrowse_click 2.1-component-selection\n" +
      DumpLine("browser") + "browse_choose\nwait_idle\nbcf_topic 0\nwait_idle\n" +
      DumpLine("example") + "drop " + (dir_ / "broken.bcfzip").string() + "\nwait_idle\nopen_bcf " +
      (dir_ / "empty").string() + "\nwait_idle\n" + DumpLine("broken") + "quit\n";
  ASSERT_EQ(RunApp(script, "other"), 0);
  const json b = Dump("browser");
  EXPECT_EQ(b["browser"]["field"], "open");
  EXPECT_NE(b["browser"]["note"].get<std::string>().find("BCF folder"), std::string::npos)
      << b["browser"].dump();
  const json x = Dump("example");
  ASSERT_TRUE(x["errors"].empty()) << x["errors"].dump();
  EXPECT_EQ(x["bcf"]["version"], "2.1");
  ASSERT_EQ(x["bcf"]["topics"].size(), 1u);
  EXPECT_EQ(x["bcf"]["topics"][0]["title"], "Component Selection");
  EXPECT_EQ(x["bcf"]["chosen"], 0);
  // Its GUIDs are not in the tiny model: nothing selected, and the window says so.
  EXPECT_TRUE(x["selection"].is_null());
  EXPECT_NE(x["bcf"]["message"].get<std::string>().find(
                "no element with IfcGuid 1GU8BMEqHBQxVAbwRD$4Jj (nor the other 2)"),
            std::string::npos)
      << x["bcf"]["message"];
  // Its camera is still the view's (in this model's frame; it looks at nothing of it).
  EXPECT_NEAR(x["view_camera"]["fov_y_rad"].get<double>(), 60 * M_PI / 180, 1e-9);
  // A damaged file and a BCF without topics: errors in the window, the example stays open.
  const json r = Dump("broken");
  ASSERT_EQ(r["errors"].size(), 2u) << r["errors"].dump();
  EXPECT_NE(r["errors"][0].get<std::string>().find("broken.bcfzip"), std::string::npos)
      << r["errors"][0];
  EXPECT_NE(r["errors"][1].get<std::string>().find("empty"), std::string::npos) << r["errors"][1];
  EXPECT_EQ(r["bcf"]["topics"].size(), 1u);
  EXPECT_TRUE(r["project_open"].get<bool>());
}

}  // namespace
}  // namespace plumbline
