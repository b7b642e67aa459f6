// File > New project and Locate... without a window (src/app/new_project.hpp,
// project_opening.hpp), on the tiny site's own files: a new project is the unregistered project
// `plumbline new` writes and opens in the registration wizard; every bad input is an error naming
// the file and leaves no project; COLMAP (a fake) makes the map beside the project and is reused;
// Cancel stops it with nothing written; a moved model or images folder is found again only when
// it is the same one.
#include "new_project.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <thread>

#include "fake_colmap.hpp"
#include "model_mesh.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project_paths.hpp"

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class WizardNewProject : public ::testing::Test {
 protected:
  void SetUp() override {
    auto site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
    std::string name =
        "plumbline-new-project-test-";  // appended piecewise: GCC 12 warns falsely (-Wrestrict)
    name += std::to_string(::getpid());
    name += "-";
    name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  NewProjectForm SiteForm(const std::string& name) const {
    return {site_.cad_model.string(), site_.images_dir.string(), site_.map_colmap.string(), false,
            (dir_ / name).string()};
  }
  std::string ErrorOf(const NewProjectForm& form, const ColmapOptions& colmap = {}) {
    JobProgress progress;
    Result<CreatedProject> r = CreateNewProject(form, colmap, progress);
    return r.ok() ? std::string("(no error)") : r.error().message;
  }
  // The site's images, less `leave_out`, in dir_/name.
  fs::path CopyImages(const std::string& name, const std::vector<std::string>& leave_out = {}) {
    const fs::path to = dir_ / name;
    fs::create_directories(to);
    for (const fs::directory_entry& e : fs::directory_iterator(site_.images_dir))
      if (std::find(leave_out.begin(), leave_out.end(), e.path().filename().string()) ==
          leave_out.end())
        fs::copy_file(e.path(), to / e.path().filename());
    return to;
  }
  fs::path WrongModel() const {
    const fs::path p = dir_ / "wrong.obj";
    std::ofstream(p) << "o Box\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
    return p;
  }
  Site site_;
  fs::path dir_;
};

TEST_F(WizardNewProject, FromTheSitesFilesIsAnUnregisteredProjectThatOpensInTheWizard) {
  const NewProjectForm form = SiteForm("tiny.plumbline");
  JobProgress progress;
  Result<CreatedProject> r = CreateNewProject(form, {}, progress);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ProjectOpening& o = r->opening;
  ASSERT_EQ(o.kind, ProjectOpening::Kind::kUnregistered);
  EXPECT_EQ(o.path, form.project);
  ASSERT_TRUE(o.session);
  EXPECT_EQ(o.session->kind, WizardKind::kProject);
  EXPECT_EQ(o.session->source, form.project);
  EXPECT_EQ(o.session->map.keyframes.size(), site_.keyframes.size());
  EXPECT_EQ(fs::path(o.session->cad_model), fs::absolute(site_.cad_model).lexically_normal());
  EXPECT_EQ(fs::path(o.session->images_dir), fs::absolute(site_.images_dir).lexically_normal());
  EXPECT_GT(o.mesh.triangle_count(), 0u);
  std::string stage;
  int done = 0, total = 0;
  progress.Get(&stage, &done, &total);
  EXPECT_EQ(stage, "opening");

  // On disk: what `plumbline new` writes, inputs relative to the project file.
  const Result<ProjectData> saved = LoadProject(form.project);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_FALSE(saved->registered);
  EXPECT_EQ(saved->cad_model, PortableInputPath(site_.cad_model, form.project));
  EXPECT_EQ(fs::absolute(ResolveInputPath(saved->cad_model, form.project)).lexically_normal(),
            fs::absolute(site_.cad_model).lexically_normal());
  EXPECT_FALSE(saved->cad_fingerprint.empty());
  EXPECT_EQ(o.session->cad_fingerprint, saved->cad_fingerprint);

  // The wizard registers it as it registers the site (same map, same clicks).
  RegistrationClicks clicks;
  clicks.keyframe = site_.clicks.keyframe;
  clicks.cad_points = site_.clicks.cad_points;
  clicks.pixels = site_.clicks.pixels;
  Result<WizardResult> w = RunWizardRegistration(*o.session, clicks, o.mesh.edge_positions);
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_TRUE(w->report.success) << w->report.message;
  EXPECT_NEAR(w->report.cad_from_map.scale, site_.cad_from_map.scale,
              0.005 * site_.cad_from_map.scale);
}

TEST_F(WizardNewProject, EachBadInputIsAnErrorNamingTheFileAndWritesNothing) {
  struct Case {
    std::string name;
    NewProjectForm form;
    std::vector<std::string> expect;  // all in the message
  };
  std::vector<Case> cases;
  NewProjectForm f = SiteForm("missing-images.plumbline");
  f.images = (dir_ / "no-images").string();
  cases.push_back({"missing images folder", f, {"no-images", "images folder not found"}});

  f = SiteForm("images-missing.plumbline");
  f.images = CopyImages("some-images", {"kf_0003.jpg", "kf_0007.jpg", "kf_0011.jpg"}).string();
  cases.push_back(
      {"map names images not there", f, {"some-images", "3 of the map's 20", "kf_0003.jpg"}});

  f = SiteForm("size.plumbline");
  f.images = CopyImages("resized").string();
  cv::imwrite((fs::path(f.images) / "kf_0005.jpg").string(),
              cv::Mat(180, 320, CV_8UC3, cv::Scalar(90, 90, 90)));
  cases.push_back({"image size mismatch", f, {"kf_0005.jpg", "320x180", "640x360"}});

  // A map of one keyframe: the site's first image and camera, no points.
  const fs::path one = dir_ / "one-keyframe";
  fs::create_directories(one);
  fs::copy_file(site_.map_colmap / "cameras.txt", one / "cameras.txt");
  {
    std::ifstream in(site_.map_colmap / "images.txt");
    std::ofstream out(one / "images.txt");
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      out << line << "\n\n";
      break;
    }
    std::ofstream(one / "points3D.txt") << "# 3D point list\n";
  }
  f = SiteForm("one.plumbline");
  f.map = one.string();
  cases.push_back({"map with one keyframe", f, {"one-keyframe", "1 keyframe"}});

  const fs::path empty_model = dir_ / "empty.obj";
  std::ofstream(empty_model) << "# no geometry\nv 0 0 0\n";
  f = SiteForm("empty-model.plumbline");
  f.model = empty_model.string();
  cases.push_back({"model without elements", f, {"empty.obj"}});

  f = SiteForm("exists.plumbline");
  std::ofstream(f.project) << "an engineer's file";
  cases.push_back({"project file already there", f, {"exists.plumbline", "already exists"}});

  f = SiteForm("no-map.plumbline");
  f.map.clear();
  cases.push_back({"no map given", f, {"give the map"}});

  for (const Case& c : cases) {
    const bool existed = fs::exists(c.form.project);
    const std::string error = ErrorOf(c.form);
    for (const std::string& e : c.expect)
      EXPECT_NE(error.find(e), std::string::npos) << c.name << ": " << error;
    if (!existed) {
      EXPECT_FALSE(fs::exists(c.form.project)) << c.name;
    }
  }
  EXPECT_EQ(Slurp(dir_ / "exists.plumbline"), "an engineer's file");
}

TEST_F(WizardNewProject, BuildsTheMapWithColmapBesideTheProjectAndReusesIt) {
  ColmapOptions colmap;
  colmap.program = plumbline::testing::WriteFakeColmap(dir_ / "bin", site_.map_colmap).string();
  NewProjectForm form = SiteForm("mapped.plumbline");
  form.map.clear();
  form.use_colmap = true;
  JobProgress progress;
  Result<CreatedProject> r = CreateNewProject(form, colmap, progress);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->opening.kind, ProjectOpening::Kind::kUnregistered);
  const fs::path map_dir = dir_ / "mapped.colmap";
  EXPECT_EQ(ColmapFolderFor(form.project), map_dir);
  EXPECT_TRUE(fs::exists(map_dir / "map.json"));
  const Result<ProjectData> saved = LoadProject(form.project);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(ResolveInputPath(saved->map_source, form.project).lexically_normal(),
            map_dir / "models" / "0");
  const std::string calls = Slurp(dir_ / "bin" / "calls.txt");
  EXPECT_EQ(std::count(calls.begin(), calls.end(), '\n'), 4)
      << calls;  // extract, match, map, convert

  // Again with the same name (the project removed): the map is reused, COLMAP not run.
  fs::remove(form.project);
  Result<CreatedProject> again = CreateNewProject(form, colmap, progress);
  ASSERT_TRUE(again.ok()) << again.error().message;
  ASSERT_FALSE(again->notes.empty());
  EXPECT_NE(again->notes[0].find("reused"), std::string::npos) << again->notes[0];
  EXPECT_EQ(Slurp(dir_ / "bin" / "calls.txt"), calls);

  // A folder of that name without a map is not overwritten.
  form.project = (dir_ / "other.plumbline").string();
  fs::create_directories(dir_ / "other.colmap");
  EXPECT_NE(ErrorOf(form, colmap).find("other.colmap: exists but holds no map.json"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(form.project));
}

TEST_F(WizardNewProject, CancelStopsColmapAndWritesNothing) {
  ColmapOptions colmap;
  colmap.program =
      plumbline::testing::WriteFakeColmap(dir_ / "bin", site_.map_colmap, "feature_extractor")
          .string();
  NewProjectForm form = SiteForm("cancelled.plumbline");
  form.use_colmap = true;
  JobProgress progress;
  std::optional<Result<CreatedProject>> r;
  const auto start = std::chrono::steady_clock::now();
  std::thread run([&] { r.emplace(CreateNewProject(form, colmap, progress)); });
  std::string stage;
  int done = 0, total = 0;
  for (int i = 0; i < 200 && stage != "COLMAP extract"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    progress.Get(&stage, &done, &total);
  }
  EXPECT_EQ(stage, "COLMAP extract");
  EXPECT_EQ(done, 1);
  EXPECT_EQ(total, 20);
  progress.Cancel();
  run.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0)
      << "the fake sleeps 30 s: it was not stopped";
  ASSERT_TRUE(r.has_value());
  ASSERT_FALSE(r->ok());
  EXPECT_EQ(r->error().message, "cancelled");
  EXPECT_FALSE(fs::exists(form.project));
  EXPECT_FALSE(fs::exists(dir_ / "cancelled.colmap"));
}

TEST_F(WizardNewProject, AMovedModelOrImagesFolderIsFoundAgainOnlyWhenItIsTheSame) {
  fs::create_directories(dir_ / "cad");
  fs::copy_file(site_.cad_model, dir_ / "cad" / "model.glb");
  NewProjectForm form = SiteForm("moved.plumbline");
  form.model = (dir_ / "cad" / "model.glb").string();
  form.images = CopyImages("images").string();
  JobProgress progress;
  ASSERT_TRUE(CreateNewProject(form, {}, progress).ok());
  fs::rename(dir_ / "cad", dir_ / "moved-cad");
  fs::rename(dir_ / "images", dir_ / "moved-images");

  Result<ProjectOpening> o = OpenAnyProjectFile(form.project);
  ASSERT_TRUE(o.ok()) << o.error().message;
  ASSERT_EQ(o->kind, ProjectOpening::Kind::kMissingInputs);
  ASSERT_EQ(o->missing.size(), 2u);
  EXPECT_EQ(o->missing[0].input, "model");
  EXPECT_EQ(fs::path(o->missing[0].path).lexically_normal(), dir_ / "cad" / "model.glb");
  EXPECT_EQ(o->missing[1].input, "images");
  EXPECT_EQ(fs::path(o->missing[1].path).lexically_normal(), dir_ / "images");

  const std::string before = Slurp(form.project);
  std::vector<std::string> done;
  Result<ProjectOpening> wrong = RelinkAndOpen(form.project, {WrongModel(), ""}, &done);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("not the project's model"), std::string::npos)
      << wrong.error().message;
  fs::create_directories(dir_ / "empty-images");
  Result<ProjectOpening> no_images =
      RelinkAndOpen(form.project, {"", dir_ / "empty-images"}, &done);
  ASSERT_FALSE(no_images.ok());
  EXPECT_NE(no_images.error().message.find("20 of the map's 20 keyframe images are missing"),
            std::string::npos)
      << no_images.error().message;
  EXPECT_EQ(Slurp(form.project), before);  // refused: the file is as it was

  Result<ProjectOpening> model =
      RelinkAndOpen(form.project, {dir_ / "moved-cad" / "model.glb", ""}, &done);
  ASSERT_TRUE(model.ok()) << model.error().message;
  ASSERT_EQ(model->kind, ProjectOpening::Kind::kMissingInputs);  // the images are still away
  ASSERT_EQ(model->missing.size(), 1u);
  EXPECT_EQ(model->missing[0].input, "images");
  Result<ProjectOpening> images = RelinkAndOpen(form.project, {"", dir_ / "moved-images"}, &done);
  ASSERT_TRUE(images.ok()) << images.error().message;
  EXPECT_EQ(images->kind, ProjectOpening::Kind::kUnregistered);
  const Result<ProjectData> saved = LoadProject(form.project);
  ASSERT_TRUE(saved.ok());
  EXPECT_EQ(saved->cad_model, "moved-cad/model.glb");  // relative to the project file
  EXPECT_EQ(saved->images_dir, "moved-images");
}

// Locate... on a project of two flights: the chosen flight's moved images are relinked, the other
// flight's are left as they were.
TEST_F(WizardNewProject, LocateRelinksTheChosenFlightsImagesOnly) {
  NewProjectForm form = SiteForm("flights.plumbline");
  form.images = CopyImages("images").string();
  JobProgress progress;
  ASSERT_TRUE(CreateNewProject(form, {}, progress).ok());
  Result<ProjectData> p = LoadProject(form.project);
  ASSERT_TRUE(p.ok()) << p.error().message;
  ProjectFlight later = *p;
  later.date = "2026-04-06";
  later.images_dir = CopyImages("images2").string();
  ASSERT_TRUE(AddFlight(*p, later).ok());
  ASSERT_TRUE(SaveProject(*p, form.project).ok());
  fs::rename(dir_ / "images", dir_ / "moved-images");

  // The latest flight's images are there; the first flight's are not.
  Result<ProjectOpening> latest = OpenAnyProjectFile(form.project);
  ASSERT_TRUE(latest.ok()) << latest.error().message;
  EXPECT_EQ(latest->kind, ProjectOpening::Kind::kUnregistered);
  Result<ProjectOpening> first = OpenAnyProjectFile(form.project, "1");
  ASSERT_TRUE(first.ok()) << first.error().message;
  ASSERT_EQ(first->kind, ProjectOpening::Kind::kMissingInputs);
  EXPECT_EQ(first->flight, "1");
  std::vector<std::string> done;
  Result<ProjectOpening> relinked =
      RelinkAndOpen(form.project, {"", dir_ / "moved-images"}, &done, "1");
  ASSERT_TRUE(relinked.ok()) << relinked.error().message;
  EXPECT_EQ(relinked->kind, ProjectOpening::Kind::kUnregistered);
  Result<ProjectData> saved = LoadProject(form.project);
  ASSERT_TRUE(saved.ok());
  ASSERT_TRUE(SelectFlight(*saved, "1").ok());
  EXPECT_EQ(saved->images_dir, "moved-images");
  ASSERT_EQ(saved->other_flights.size(), 1u);
  EXPECT_EQ(saved->other_flights[0].images_dir, later.images_dir);
}

}  // namespace
}  // namespace plumbline::app
