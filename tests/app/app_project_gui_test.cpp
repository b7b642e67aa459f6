// File > New project, Locate... and recent projects in the real plumbline-app under Xvfb (issue
// 12 item 3), driven by --script and checked through --dump-state: a new project from the tiny
// site's files opens the registration wizard, four clicks and Accept register it into its own
// file, which then opens for inspection, and the saved clicks make `plumbline register` do the
// same; an unregistered project opens the wizard; bad inputs are errors naming the file and write
// nothing; a moved model is asked for, a wrong one refused; the browser lists folders first and
// the field's files; recent projects survive a restart; COLMAP (a fake) runs with progress and
// Cancel. Screenshots of the dialogs are kept in SCRATCH_DIR/../app_project_screens.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "fake_colmap.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class AppProjectGui : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(SCRATCH_DIR) / t->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    shots_ = fs::path(SCRATCH_DIR).parent_path() / "app_project_screens";
    fs::create_directories(shots_);
    Result<Site> site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
    model_ = fs::absolute(site_.cad_model).lexically_normal();
    images_ = fs::absolute(site_.images_dir).lexically_normal();
    map_ = fs::absolute(site_.map_colmap).lexically_normal();
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Runs the app on `args` with `script` (and `env` before it); its exit status, -1 if it did not
  // exit.
  int RunApp(const std::string& args, const std::string& script, const std::string& tag,
             const std::string& env = "") {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    const std::string cmd = env + " XDG_CONFIG_HOME='" + (dir_ / "config").string() +
                            "' xvfb-run -a -s '-screen 0 1600x1000x24' " +
                            std::string(PLUMBLINE_APP) + " " + args + " --script '" +
                            script_file.string() + "' > '" + (dir_ / (tag + ".log")).string() +
                            "' 2>&1";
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
  static std::string Q(const fs::path& p) {
    return std::string(1, '\'').append(p.string()).append(1, '\'');
  }
  std::string NewProject(const fs::path& images, const std::string& map, const fs::path& project,
                         const fs::path& model = {}) const {
    return "new_project " + (model.empty() ? model_ : model).string() + " " + images.string() +
           " " + map + " " + project.string() + "\n";
  }
  // The registration wizard's clicks: the site's four CAD corners, then its four pixels in keyframe
  // 0.
  std::string CornerClicks() const {
    std::string script = "look_at_element " + site_.clicks.element + "\nwait_frames 2\n";
    char line[160];
    for (const Eigen::Vector3d& p : site_.clicks.cad_points) {
      std::snprintf(line, sizeof(line), "click_model_point %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
      script += line;
    }
    for (const Eigen::Vector2d& p : site_.clicks.pixels) {
      std::snprintf(line, sizeof(line), "click_image %.6f %.6f\n", p.x(), p.y());
      script += line;
    }
    return script;
  }
  // An unregistered project of the site's files, as `plumbline new` writes it.
  void MakeUnregistered(const fs::path& file, const fs::path& model = {},
                        const fs::path& images = {}) {
    Result<NewProjectReport> made = MakeNewProject(
        {model.empty() ? model_ : model, images.empty() ? images_ : images, map_}, file);
    ASSERT_TRUE(made.ok()) << made.error().message;
    ASSERT_TRUE(SaveProject(made->project, file).ok());
  }
  // A copy of the registered tiny project at `file`, its inputs found from there.
  void CopyRegistered(const fs::path& file) {
    Result<ProjectData> p = LoadProject(TINY_PROJECT);
    ASSERT_TRUE(p.ok()) << p.error().message;
    RebaseInputPaths(*p, TINY_PROJECT, file);
    ASSERT_TRUE(SaveProject(*p, file).ok());
  }
  fs::path CopyImages(const std::string& name, const std::vector<std::string>& leave_out = {}) {
    const fs::path to = dir_ / name;
    fs::create_directories(to);
    for (const fs::directory_entry& e : fs::directory_iterator(images_))
      if (std::find(leave_out.begin(), leave_out.end(), e.path().filename().string()) ==
          leave_out.end())
        fs::copy_file(e.path(), to / e.path().filename());
    return to;
  }
  static std::string Last(const json& errors) {
    return errors.empty() ? std::string() : errors.back().get<std::string>();
  }
  static bool Has(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  }

  fs::path dir_, shots_, model_, images_, map_;
  Site site_;
};

// The whole way in the window: New project from the site's files, the wizard, four clicks, Save
// clicks, Register, Accept into the same file, which opens for inspection; the clicks file makes
// `plumbline register` reproduce the registration.
TEST_F(AppProjectGui, NewProjectFromTheSitesFilesIsRegisteredInTheWizardAndOpens) {
  const fs::path project = dir_ / "mine.plumbline", clicks = dir_ / "mine.clicks.json";
  std::string script = "wait_idle\nfile_new\nbrowse model " + model_.parent_path().string() +
                       "\nwait_frames 3\n" + Shot("new-project-browser.png") + "browse_click " +
                       model_.filename().string() + "\nbrowse_choose\nwait_frames 2\n" +
                       Dump("picked.json") + NewProject(images_, map_.string(), project) +
                       "wait_idle\nwait_frames 3\n" + Dump("wizard.json") +
                       Shot("wizard-on-new-project.png") + CornerClicks() + "save_clicks " +
                       clicks.string() + "\nwizard run\nwait_idle\n" + Dump("result.json") +
                       "wizard accept\nwait_idle\n" + Dump("accepted.json") + "quit\n";
  ASSERT_EQ(RunApp("", script, "new"), 0);

  const json picked = ReadJson("picked.json");
  EXPECT_TRUE(picked["new_project"]["open"].get<bool>());
  EXPECT_EQ(picked["new_project"]["model"], model_.string());
  EXPECT_FALSE(picked["browser"]["open"].get<bool>());

  const json w = ReadJson("wizard.json");
  ASSERT_TRUE(w["errors"].empty()) << w["errors"].dump();
  EXPECT_EQ(w["mode"], "register");
  EXPECT_FALSE(w["project_open"].get<bool>());
  EXPECT_FALSE(w["new_project"]["open"].get<bool>());
  EXPECT_EQ(w["wizard"]["kind"], "project");
  EXPECT_EQ(w["wizard"]["session"], project.string());
  EXPECT_EQ(w["wizard"]["out_path"], project.string());  // Accept saves into the same file
  EXPECT_TRUE(w["shown_keyframe"]["loaded"].get<bool>()) << w["shown_keyframe"].dump();
  ASSERT_FALSE(w["recent_projects"]["projects"].empty());
  EXPECT_EQ(w["recent_projects"]["projects"][0]["path"], project.string());

  const json r = ReadJson("result.json");
  ASSERT_TRUE(r["errors"].empty()) << r["errors"].dump();
  ASSERT_TRUE(r["wizard"]["result"]["success"].get<bool>()) << r["wizard"]["result"].dump();
  // The wizard checks every keyframe against the model, as `plumbline register` does.
  EXPECT_EQ(r["wizard"]["result"]["keyframe_check"]["agrees"], 20) << r["wizard"]["result"].dump();

  const json a = ReadJson("accepted.json");
  ASSERT_TRUE(a["errors"].empty()) << a["errors"].dump();
  EXPECT_TRUE(a["project_open"].get<bool>());
  EXPECT_EQ(a["mode"], "inspect");
  EXPECT_EQ(a["project"], project.string());
  EXPECT_EQ(a["keyframe_check"]["agrees"], 20) << a["keyframe_check"].dump();
  EXPECT_EQ(a["keyframe_check"]["excluded"], 0);
  const Result<ProjectData> p = LoadProject(project);
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_TRUE(p->registered);
  EXPECT_EQ(p->keyframe_checks.size(), p->map.keyframes.size());
  EXPECT_FALSE(p->planes.empty());
  EXPECT_EQ(p->cad_model, PortableInputPath(model_, project));  // relative to the project file
  EXPECT_FALSE(fs::path(p->cad_model).is_absolute());
  EXPECT_FALSE(p->cad_fingerprint.empty());
  EXPECT_EQ(ResolveInputPath(p->map_source, project).lexically_normal(), map_);
  EXPECT_NEAR(p->registration.cad_from_map.scale,
              r["wizard"]["result"]["cad_from_map"]["scale"].get<double>(), 1e-12);

  // The clicks file names the keyframe by id and image; the CLI registers a copy with it alike.
  const Result<RegistrationClicks> saved = ReadClicksJson(clicks);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(saved->keyframe, site_.clicks.keyframe);
  EXPECT_EQ(saved->image, "kf_0000.jpg");
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((saved->cad_points[i] - site_.clicks.cad_points[i]).norm(), 1e-5);
  const fs::path copy = dir_ / "cli.plumbline";
  fs::copy_file(project, copy);
  const std::string cli = std::string(PLUMBLINE_CLI) + " register " + Q(copy) + " --clicks " +
                          Q(clicks) + " > " + Q(dir_ / "cli.json") + " 2>&1";
  ASSERT_EQ(std::system(cli.c_str()), 0) << "see " << (dir_ / "cli.json");
  const Result<ProjectData> by_cli = LoadProject(copy);
  ASSERT_TRUE(by_cli.ok());
  const Sim3d& g = p->registration.cad_from_map;
  const Sim3d& c = by_cli->registration.cad_from_map;
  EXPECT_NEAR(c.scale, g.scale, 1e-6 * g.scale);
  EXPECT_LT((c.translation - g.translation).norm(), 1e-4);
  EXPECT_LT(c.rotation.angularDistance(g.rotation), 1e-6);
}

TEST_F(AppProjectGui, AnUnregisteredProjectOpensInTheWizardFromTheCommandLineAndFromFileOpen) {
  const fs::path unregistered = dir_ / "unregistered.plumbline",
                 registered = dir_ / "registered.plumbline";
  MakeUnregistered(unregistered);
  CopyRegistered(registered);
  ASSERT_EQ(RunApp(Q(unregistered), "wait_idle\n" + Dump("cli.json") + "quit\n", "cli"), 0);
  ASSERT_EQ(RunApp(Q(registered),
                   "wait_idle\n" + Dump("before.json") + "open " + unregistered.string() +
                       "\nwait_idle\n" + Dump("open.json") + "quit\n",
                   "open"),
            0);
  const json before = ReadJson("before.json");
  EXPECT_TRUE(before["project_open"].get<bool>());
  EXPECT_TRUE(before["wizard"]["kind"].is_null());
  for (const char* name : {"cli.json", "open.json"}) {
    const json j = ReadJson(name);
    ASSERT_TRUE(j["errors"].empty()) << name << ": " << j["errors"].dump();
    EXPECT_EQ(j["mode"], "register") << name;
    EXPECT_FALSE(j["project_open"].get<bool>()) << name;
    EXPECT_EQ(j["wizard"]["kind"], "project") << name;
    EXPECT_EQ(j["wizard"]["session"], unregistered.string()) << name;
    EXPECT_EQ(j["wizard"]["out_path"], unregistered.string()) << name;
    EXPECT_TRUE(j["shown_keyframe"]["loaded"].get<bool>()) << name;
    EXPECT_EQ(j["shown_keyframe"]["image"], (images_ / "kf_0000.jpg").string()) << name;
  }
}

TEST_F(AppProjectGui, BadInputsAreErrorsNamingTheFileAndWriteNothing) {
  const fs::path some = CopyImages("some-images", {"kf_0003.jpg", "kf_0007.jpg", "kf_0011.jpg"});
  const fs::path resized = CopyImages("resized");
  cv::imwrite((resized / "kf_0005.jpg").string(),
              cv::Mat(180, 320, CV_8UC3, cv::Scalar(90, 90, 90)));
  const fs::path p1 = dir_ / "p1.plumbline", p2 = dir_ / "p2.plumbline", p3 = dir_ / "p3.plumbline";
  const std::string script =
      "wait_idle\nfile_new\n" + NewProject(dir_ / "no-images", map_.string(), p1) +
      "wait_idle\nwait_frames 2\n" + Dump("missing.json") + Shot("new-project-error.png") +
      NewProject(some, map_.string(), p2) + "wait_idle\n" + Dump("absent.json") +
      NewProject(resized, map_.string(), p3) + "wait_idle\nwait_frames 2\n" + Dump("size.json") +
      Shot("new-project-three-errors.png") + "quit\n";
  ASSERT_EQ(RunApp("", script, "bad"), 0);
  struct Case {
    const char* dump;
    std::vector<std::string> expect;
  };
  for (const Case& c :
       {Case{"missing.json", {(dir_ / "no-images").string(), "images folder not found"}},
        Case{"absent.json",
             {some.string(), "3 of the map's 20 keyframe images are missing", "kf_0003.jpg"}},
        Case{"size.json", {(resized / "kf_0005.jpg").string(), "320x180", "640x360"}}}) {
    const json j = ReadJson(c.dump);
    const std::string error = Last(j["errors"]);
    for (const std::string& e : c.expect) EXPECT_TRUE(Has(error, e)) << c.dump << ": " << error;
    EXPECT_TRUE(Has(error, "new project: ")) << error;
    EXPECT_EQ(j["new_project"]["error"].get<std::string>(),
              error.substr(std::string("new project: ").size()));
    EXPECT_TRUE(j["new_project"]["open"].get<bool>());  // the window stays, with the fields
    EXPECT_FALSE(j["new_project"]["creating"].get<bool>());
    EXPECT_TRUE(j["wizard"]["session"].is_null());
    EXPECT_EQ(j["mode"], "inspect");
  }
  EXPECT_EQ(ReadJson("size.json")["errors"].size(), 3u);
  for (const fs::path& p : {p1, p2, p3}) EXPECT_FALSE(fs::exists(p)) << p;
}

// A registered project whose model was moved: the Locate prompt names it and where it was looked
// for; a wrong model is refused (the banner says why, the file is unchanged); the right one,
// picked in the browser, is saved into the project, which opens.
TEST_F(AppProjectGui, AMovedModelIsAskedForAWrongOneRefusedTheRightOneOpensTheProject) {
  const fs::path project = dir_ / "moved.plumbline", old_model = dir_ / "cad" / "model.glb";
  fs::create_directories(old_model.parent_path());
  fs::copy_file(model_, old_model);
  CopyRegistered(project);
  {
    Result<ProjectData> p = LoadProject(project);
    ASSERT_TRUE(p.ok());
    p->cad_model = PortableInputPath(old_model, project);
    ASSERT_TRUE(SaveProject(*p, project).ok());
  }
  fs::rename(dir_ / "cad", dir_ / "moved-cad");
  const fs::path wrong = dir_ / "wrong.obj";
  std::ofstream(wrong) << "o Box\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  const std::string script =
      "wait_idle\nwait_frames 2\n" + Dump("locate.json") + Shot("locate-prompt.png") +
      "browse locate_model " + old_model.string() + "\nbrowse_click moved-cad\nwait_frames 3\n" +
      Shot("locate-browser.png") + Dump("browser.json") + "relink model " + wrong.string() +
      "\nwait_idle\n" + Dump("wrong.json") + "browse locate_model " +
      (dir_ / "moved-cad").string() + "\nbrowse_double model.glb\nwait_idle\n" +
      Dump("opened.json") + "quit\n";
  const std::string before = [&] {
    std::ifstream in(project, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  ASSERT_EQ(RunApp(Q(project), script, "locate"), 0);

  const json l = ReadJson("locate.json");
  ASSERT_FALSE(l["missing_inputs"].is_null()) << l["errors"].dump();
  EXPECT_EQ(l["missing_inputs"]["project"], project.string());
  ASSERT_EQ(l["missing_inputs"]["inputs"].size(), 1u);
  EXPECT_EQ(l["missing_inputs"]["inputs"][0]["input"], "model");
  EXPECT_EQ(
      fs::path(l["missing_inputs"]["inputs"][0]["path"].get<std::string>()).lexically_normal(),
      old_model);
  EXPECT_FALSE(l["project_open"].get<bool>());
  EXPECT_TRUE(l["errors"].empty()) << l["errors"].dump();  // a question, not an error

  const json b = ReadJson("browser.json");
  EXPECT_EQ(b["browser"]["field"], "locate_model");
  EXPECT_EQ(b["browser"]["folder"], (dir_ / "moved-cad").string());
  ASSERT_EQ(b["browser"]["entries"].size(), 2u) << b["browser"].dump();
  EXPECT_EQ(b["browser"]["entries"][1]["name"], "model.glb");

  const json w = ReadJson("wrong.json");
  const std::string error = Last(w["errors"]);
  EXPECT_TRUE(Has(error, "wrong.obj") && Has(error, "not the project's model")) << error;
  EXPECT_FALSE(w["missing_inputs"].is_null());
  EXPECT_EQ(w["missing_inputs"]["error"].get<std::string>(),
            error.substr(std::string("relink: ").size()));
  EXPECT_FALSE(w["project_open"].get<bool>());

  const json o = ReadJson("opened.json");
  EXPECT_EQ(o["errors"].size(), 1u) << o["errors"].dump();
  EXPECT_TRUE(o["project_open"].get<bool>());
  EXPECT_EQ(o["project"], project.string());
  EXPECT_EQ(o["mode"], "inspect");
  EXPECT_TRUE(o["missing_inputs"].is_null());
  const Result<ProjectData> after = LoadProject(project);
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after->cad_model, "moved-cad/model.glb");
  EXPECT_NE(before, [&] {
    std::ifstream in(project, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }());
}

TEST_F(AppProjectGui, TheBrowserListsFoldersFirstAndTheFieldsFiles) {
  const fs::path d = dir_ / "files";
  for (const char* f : {"b_folder", "A_folder", ".hidden"}) fs::create_directories(d / f);
  for (const char* f : {"z.glb", "a.IFC", "m.obj", "notes.txt", "map.msg", "x.json", "photo.jpg"})
    std::ofstream(d / f) << "x";
  const std::string script =
      "wait_idle\nfile_new\nbrowse model " + d.string() + "\n" + Dump("model.json") +
      "browse map " + d.string() + "\n" + Dump("map.json") + "browse images " + d.string() +
      "\nwait_frames 3\n" + Shot("browser-images.png") + Dump("images.json") + "browse model " +
      d.string() + "\nbrowse_click A_folder\n" + Dump("entered.json") +
      "browse_click ..\nbrowse_click z.glb\nbrowse_choose\n" + Dump("chosen.json") + "quit\n";
  ASSERT_EQ(RunApp("", script, "browser"), 0);
  auto names = [](const json& j) {
    std::vector<std::string> out;
    for (const json& e : j["browser"]["entries"])
      out.push_back(e["name"].get<std::string>() + (e["folder"].get<bool>() ? "/" : ""));
    return out;
  };
  EXPECT_EQ(names(ReadJson("model.json")),
            (std::vector<std::string>{"../", "A_folder/", "b_folder/", "a.IFC", "m.obj", "z.glb"}));
  EXPECT_EQ(names(ReadJson("map.json")),
            (std::vector<std::string>{"../", "A_folder/", "b_folder/", "map.msg", "x.json"}));
  const json images = ReadJson("images.json");
  EXPECT_EQ(names(images),
            (std::vector<std::string>{"../", "A_folder/", "b_folder/", "photo.jpg"}));
  EXPECT_EQ(images["browser"]["note"], "1 image here");
  EXPECT_EQ(ReadJson("entered.json")["browser"]["folder"], (d / "A_folder").string());
  const json chosen = ReadJson("chosen.json");
  EXPECT_FALSE(chosen["browser"]["open"].get<bool>());
  EXPECT_EQ(chosen["new_project"]["model"], (d / "z.glb").string());
  EXPECT_TRUE(chosen["errors"].empty()) << chosen["errors"].dump();
}

TEST_F(AppProjectGui, RecentProjectsSurviveARestart) {
  const fs::path a = dir_ / "a.plumbline", b = dir_ / "b.plumbline", u = dir_ / "u.plumbline";
  CopyRegistered(a);
  CopyRegistered(b);
  MakeUnregistered(u);
  ASSERT_EQ(RunApp(Q(a),
                   "wait_idle\nopen " + b.string() + "\nwait_idle\nopen " + u.string() +
                       "\nwait_idle\nquit\n",
                   "first"),
            0);
  fs::remove(b);
  ASSERT_EQ(RunApp("",
                   "wait_idle\nfile_new\nwait_frames 3\n" + Shot("new-project-recent.png") +
                       Dump("listed.json") + "open_recent 2\nwait_idle\n" + Dump("reopened.json") +
                       "quit\n",
                   "second"),
            0);
  const json listed = ReadJson("listed.json");
  EXPECT_EQ(listed["recent_projects"]["file"],
            (dir_ / "config" / "plumbline" / "recent.json").string());
  const json& projects = listed["recent_projects"]["projects"];
  ASSERT_EQ(projects.size(), 3u) << projects.dump();
  EXPECT_EQ(projects[0]["path"], u.string());
  EXPECT_TRUE(projects[0]["exists"].get<bool>());
  EXPECT_EQ(projects[1]["path"], b.string());
  EXPECT_FALSE(projects[1]["exists"].get<bool>());  // shown greyed, "(missing)"
  EXPECT_EQ(projects[2]["path"], a.string());
  const json reopened = ReadJson("reopened.json");
  ASSERT_TRUE(reopened["errors"].empty()) << reopened["errors"].dump();
  EXPECT_TRUE(reopened["project_open"].get<bool>());
  EXPECT_EQ(reopened["project"], a.string());
  EXPECT_EQ(reopened["recent_projects"]["projects"][0]["path"], a.string());  // the newest again

  // A broken file is an empty list, not an error.
  std::ofstream(dir_ / "config" / "plumbline" / "recent.json", std::ios::trunc) << "{ broken";
  ASSERT_EQ(RunApp("", "wait_idle\n" + Dump("broken.json") + "quit\n", "broken"), 0);
  const json broken = ReadJson("broken.json");
  EXPECT_TRUE(broken["recent_projects"]["projects"].empty());
  EXPECT_TRUE(broken["errors"].empty()) << broken["errors"].dump();
}

// "build the map with COLMAP" with a fake colmap on PATH: the map goes to <name>.colmap/, the
// wizard opens; a second run shows COLMAP's stage and done/total, and Cancel stops it with
// nothing written.
TEST_F(AppProjectGui, BuildingTheMapWithColmapShowsProgressAndCanBeCancelled) {
  const fs::path bin = dir_ / "bin", slow = dir_ / "slow-bin";
  plumbline::testing::WriteFakeColmap(bin, map_);
  plumbline::testing::WriteFakeColmap(slow, map_, "feature_extractor");
  const fs::path mapped = dir_ / "mapped.plumbline", cancelled = dir_ / "cancelled.plumbline";
  ASSERT_EQ(RunApp("",
                   "wait_idle\n" + NewProject(images_, "colmap", mapped) + "wait_idle\n" +
                       Dump("mapped.json") + "quit\n",
                   "colmap", "PATH='" + bin.string() + "':\"$PATH\""),
            0);
  const json m = ReadJson("mapped.json");
  ASSERT_TRUE(m["errors"].empty()) << m["errors"].dump();
  EXPECT_EQ(m["wizard"]["kind"], "project");
  EXPECT_EQ(m["wizard"]["session"], mapped.string());
  EXPECT_TRUE(m["new_project"]["use_colmap"].get<bool>());
  EXPECT_EQ(m["new_project"]["colmap_folder"], (dir_ / "mapped.colmap").string());
  EXPECT_TRUE(fs::exists(dir_ / "mapped.colmap" / "map.json"));
  const Result<ProjectData> p = LoadProject(mapped);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->map_source, "mapped.colmap/models/0");

  ASSERT_EQ(RunApp("",
                   "wait_idle\n" + NewProject(images_, "colmap", cancelled) + "wait_frames 150\n" +
                       Shot("colmap-progress.png") + Dump("running.json") +
                       "new_project_cancel\nwait_idle\n" + Dump("cancelled.json") + "quit\n",
                   "cancel", "PATH='" + slow.string() + "':\"$PATH\""),
            0);
  const json r = ReadJson("running.json");
  EXPECT_TRUE(r["new_project"]["creating"].get<bool>());
  EXPECT_EQ(r["new_project"]["stage"], "COLMAP extract");
  EXPECT_EQ(r["new_project"]["done"], 1);
  EXPECT_EQ(r["new_project"]["total"], 20);
  const json c = ReadJson("cancelled.json");
  EXPECT_TRUE(c["errors"].empty()) << c["errors"].dump();
  EXPECT_FALSE(c["new_project"]["creating"].get<bool>());
  EXPECT_TRUE(Has(c["status"].get<std::string>(), "cancelled")) << c["status"];
  EXPECT_FALSE(fs::exists(cancelled));
  EXPECT_FALSE(fs::exists(dir_ / "cancelled.colmap"));
}

}  // namespace
}  // namespace plumbline
