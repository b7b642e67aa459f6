// The real plumbline-app under Xvfb (Mesa llvmpipe) on the registered tiny site, for issue 7
// items 4-5: the inspection region marked with Shift+click (and a Shift+drag box) is tinted,
// saved in the project and restored on reopening; texturing from the window, then a scripted
// fly-through along a fixed path with a fixed time step, each frame compared with the texture
// module's CPU ray tracer (TexturedModelRenderer) rendering the same textured model through the
// camera the window drew with; a project without planes is an error in the window.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The texel size the fly test textures with (2 cm: the tiny site's 640x360 images give no more).
constexpr double kTexelM = 0.02;
// Frames against the CPU render of the same pose and model: measured 56.4-56.5 dB on llvmpipe
// (docs/workstation.md, "Tests"), against another pose's render 13.7-16.2 dB. The margin is for
// GPUs, whose texture units round bilinear weights coarser than llvmpipe (8 bits or fewer).
constexpr double kMinPsnrDb = 40.0;

class AppFlyGui : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(SCRATCH_DIR) / (std::string(t->test_suite_name()) + "." + t->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Result<Site> site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
    ASSERT_TRUE(site_.has_ground_truth);
    ASSERT_GE(site_.windows.size(), 3u);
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

  int RunApp(const fs::path& project, const std::string& script, const std::string& tag) {
    const fs::path script_file = dir_ / (tag + ".script");
    std::ofstream(script_file) << script;
    // The recent-projects list goes to the test's folder, not the user's ~/.config.
    const std::string cmd = "XDG_CONFIG_HOME='" + (dir_ / "config").string() +
                            "' xvfb-run -a -s '-screen 0 1600x1000x24' " +
                            std::string(PLUMBLINE_APP) + " '" + project.string() + "' --script '" +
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
  std::string P(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_, project_;
  Site site_;
};

Eigen::Matrix4d MatrixOf(const json& column_major) {
  Eigen::Matrix4d m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m(r, c) = column_major[4 * c + r].get<double>();
  return m;
}

// The GL view's camera as the texture module's pinhole camera: OpenGL's view frame (x right, y up,
// looking down -z) to OpenCV's (x right, y down, z forward), and clip_from_view's focal lengths
// and centre in pixels (pixel centres at integers, camera.hpp; screen pixel i spans [i, i+1)).
struct PinholeView {
  Camera camera;
  Rigid3d cam_from_cad;
  int x = 0, y = 0;  // the viewport's top-left in the screenshot
};

PinholeView PinholeFromDump(const json& camera_dump) {
  const Eigen::Matrix4d view_from_cad = MatrixOf(camera_dump["view_from_cad"]);
  const Eigen::Matrix4d clip_from_view =
      MatrixOf(camera_dump["clip_from_cad"]) * view_from_cad.inverse();
  const json& vp = camera_dump["viewport"];
  PinholeView out;
  out.x = static_cast<int>(vp[0].get<double>());
  out.y = static_cast<int>(vp[1].get<double>());
  const double w = vp[2].get<double>(), h = vp[3].get<double>();
  Camera& c = out.camera;
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  c.fx = clip_from_view(0, 0) * w / 2;
  c.fy = clip_from_view(1, 1) * h / 2;
  c.cx = (1 - clip_from_view(0, 2)) * w / 2 - 0.5;
  c.cy = (1 + clip_from_view(1, 2)) * h / 2 - 0.5;
  const Eigen::Matrix3d cv_from_gl = Eigen::Vector3d(1, -1, -1).asDiagonal();
  out.cam_from_cad = Rigid3d(Eigen::Quaterniond(cv_from_gl * view_from_cad.topLeftCorner<3, 3>()),
                             cv_from_gl * view_from_cad.topRightCorner<3, 1>());
  return out;
}

// PSNR (RGB, peak 255) of the screenshot's view area against the render, over pixels whose ray
// and all four neighbours' rays hit a textured texel (so that rasterisation and ray casting
// agree on them), and that set's share of the view.
struct Comparison {
  double psnr_db = 0;
  double covered = 0;     // share of the view's pixels compared
  double stddev = 0;      // of the frame's compared pixels (grey): a blank frame has ~0
  double background = 0;  // share of the uncompared pixels in the fly-through's sky colour
};

Comparison Compare(const cv::Mat& bgr, const PinholeView& view, const TexturedView& render) {
  const int w = render.width, h = render.height;
  auto filled = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < w && v < h && render.filled[static_cast<std::size_t>(v) * w + u];
  };
  double se = 0, sum = 0, sum2 = 0;
  std::int64_t n = 0, rest = 0, sky = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(view.y + v, view.x + u);
      const bool inner = filled(u, v) && filled(u - 1, v) && filled(u + 1, v) && filled(u, v - 1) &&
                         filled(u, v + 1);
      if (!inner) {
        if (!render.hit[static_cast<std::size_t>(v) * w + u]) {
          ++rest;
          // The fly-through's background, src/app/textured_painter.hpp kFlyBackgroundRgb.
          sky +=
              std::abs(p[2] - 143) <= 2 && std::abs(p[1] - 168) <= 2 && std::abs(p[0] - 194) <= 2;
        }
        continue;
      }
      const std::size_t i = (static_cast<std::size_t>(v) * w + u) * 3;
      for (int c = 0; c < 3; ++c) {
        const double d = static_cast<double>(p[2 - c]) - render.rgb[i + c];
        se += d * d;
      }
      const double grey = (p[0] + p[1] + p[2]) / 3.0;
      sum += grey;
      sum2 += grey * grey;
      ++n;
    }
  Comparison out;
  out.covered = static_cast<double>(n) / (static_cast<double>(w) * h);
  if (n == 0) return out;
  const double mse = se / (3.0 * n);
  out.psnr_db = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99;
  out.stddev = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  out.background = rest ? static_cast<double>(sky) / rest : 1;
  return out;
}

Eigen::Vector3d EyeOf(const json& fly) {
  return {fly["eye"][0].get<double>(), fly["eye"][1].get<double>(), fly["eye"][2].get<double>()};
}
// The view direction and right in the CAD frame, from the dumped view_from_cad.
Eigen::Vector3d ForwardOf(const json& fly) {
  return -MatrixOf(fly["view_from_cad"]).block<1, 3>(2, 0).transpose();
}
Eigen::Vector3d RightOf(const json& fly) {
  return MatrixOf(fly["view_from_cad"]).block<1, 3>(0, 0).transpose();
}

// Shift+click marks elements, a second Shift+click unmarks, the region is tinted on the model, the
// click selects nothing, Ctrl+S saves it in the project, a reopened window restores it, and a
// Ctrl+Shift box over the view takes out what it covers.
TEST_F(AppFlyGui, RegionMarkedInTheWindowIsTintedSavedAndRestored) {
  const std::string a = site_.windows[0].element, b = site_.windows[1].element,
                    c = site_.windows[2].element;
  const std::string script =
      "wait_idle\nlook_at_element " + a + "\nwait_frames 2\nscreenshot " + P("before.png") +
      "\ndump_state " + P("before.json") + "\nregion_click " + a + "\nwait_frames 2\nscreenshot " +
      P("tinted.png") + "\nlook_at_element " + b + "\nregion_click " + b + "\nlook_at_element " +
      c + "\nregion_click " + c + "\nregion_click " + c + "\nwait_frames 2\ndump_state " +
      P("marked.json") + "\nkey ctrl+s\nwait_idle\ndump_state " + P("saved.json") +
      "\nlook_at_element " + a +
      "\nwait_frames 1\nregion_box 322 2 958 800 remove\nwait_frames 2\ndump_state " +
      P("boxed.json") + "\nquit\n";
  ASSERT_EQ(RunApp(project_, script, "region"), 0);
  const json marked = ReadJson("marked.json");
  ASSERT_TRUE(marked["errors"].empty()) << marked["errors"].dump();
  EXPECT_EQ(marked["region"]["elements"], json({a, b}));
  EXPECT_TRUE(marked["region"]["unsaved"].get<bool>());
  EXPECT_TRUE(marked["selection"].is_null()) << "a Shift+click must not query";
  EXPECT_FALSE(ReadJson("saved.json")["region"]["unsaved"].get<bool>());

  // Tinted: where a's face centre projects, red drops and green rises against the frame before.
  const json before = ReadJson("before.json");
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& corner : site_.windows[0].design_corners) centre += corner / 4;
  const Eigen::Vector4d clip =
      MatrixOf(before["view_camera"]["clip_from_cad"]) * centre.homogeneous();
  const json& vp = before["view_camera"]["viewport"];
  const int px =
      static_cast<int>(vp[0].get<double>() + 0.5 * (clip.x() / clip.w() + 1) * vp[2].get<double>());
  const int py =
      static_cast<int>(vp[1].get<double>() + 0.5 * (1 - clip.y() / clip.w()) * vp[3].get<double>());
  const cv::Mat plain = cv::imread(P("before.png")), tinted = cv::imread(P("tinted.png"));
  ASSERT_FALSE(plain.empty());
  ASSERT_FALSE(tinted.empty());
  const cv::Vec3b p0 = plain.at<cv::Vec3b>(py, px), p1 = tinted.at<cv::Vec3b>(py, px);
  EXPECT_LT(p1[2] + 40, p0[2]) << "red before " << int(p0[2]) << ", after " << int(p1[2]);
  EXPECT_GT(p1[1], p1[2] + 50) << "not tinted at " << px << "," << py;

  // In the project file (schema 4's region table), and back in a new window.
  const Result<ProjectData> saved = LoadProject(project_);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(saved->region, (std::vector<std::string>{a, b}));
  ASSERT_EQ(RunApp(project_, "wait_idle\ndump_state " + P("reopened.json") + "\nquit\n", "reopen"),
            0);
  const json reopened = ReadJson("reopened.json");
  EXPECT_EQ(reopened["region"]["elements"], json({a, b}));
  EXPECT_FALSE(reopened["region"]["unsaved"].get<bool>());

  // The box over the whole view, looking at a: a is taken out (its centre is in the view).
  const json boxed = ReadJson("boxed.json");
  ASSERT_TRUE(boxed["errors"].empty()) << boxed["errors"].dump();
  for (const json& name : boxed["region"]["elements"]) EXPECT_NE(name, a);
  EXPECT_TRUE(boxed["region"]["unsaved"].get<bool>());
}

// Textures the tiny project from the window, flies a fixed path (fixed dt, held keys, a mouse-look
// drag), and checks every frame against the CPU render of the same model from the dumped camera.
TEST_F(AppFlyGui, FlyThroughFramesMatchTheRayTracedTexturedModel) {
  // Start 8 m in front of window 0 and 1.5 m above it, looking at it.
  const std::array<Eigen::Vector3d, 4>& corners = site_.windows[0].design_corners;
  const Eigen::Vector3d target = (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
  const Eigen::Vector3d outward =
      -(corners[1] - corners[0]).cross(corners[3] - corners[0]).normalized();
  const Eigen::Vector3d eye = target + 8 * outward + Eigen::Vector3d(0, 1.5, 0);
  const Eigen::Vector3d forward = (target - eye).normalized();
  // Yaw from east (+x) towards north (up x east = -z), pitch up: fly_camera.hpp with +y up.
  const double yaw_deg = std::atan2(-forward.z(), forward.x()) * 180 / M_PI;
  const double pitch_deg = std::asin(forward.y()) * 180 / M_PI;
  char fly_to[160];
  std::snprintf(fly_to, sizeof(fly_to), "fly_to %.9f %.9f %.9f %.9f %.9f\n", eye.x(), eye.y(),
                eye.z(), yaw_deg, pitch_deg);
  const std::string script =
      "wait_idle\nkey t\nwait_frames 1\ndump_state " + P("untextured.json") + "\ntexture " +
      std::to_string(kTexelM) + "\nwait_idle 120\ndump_state " + P("orbit.json") +
      "\nkey t\nwait_frames 1\nfly_dt 0.05\nfly_speed 2\n" + fly_to + "wait_frames 1\nscreenshot " +
      P("f0.png") + "\ndump_state " + P("s0.json") + "\nhold w 20\nscreenshot " + P("f1.png") +
      "\ndump_state " + P("s1.json") + "\nhold d 10\ndrag 640 400 700 380 right 10\nscreenshot " +
      P("f2.png") + "\ndump_state " + P("s2.json") + "\nkey t\nwait_frames 2\nscreenshot " +
      P("back.png") + "\ndump_state " + P("back.json") + "\nquit\n";
  ASSERT_EQ(RunApp(project_, script, "fly"), 0);

  // Before texturing, T does not fly: there is nothing to fly through.
  const json untextured = ReadJson("untextured.json");
  EXPECT_FALSE(untextured["fly"]["active"].get<bool>());
  EXPECT_NE(untextured["status"].get<std::string>().find("Texture region"), std::string::npos);

  std::vector<json> states;
  for (int i = 0; i < 3; ++i) {
    states.push_back(ReadJson("s" + std::to_string(i) + ".json"));
    ASSERT_TRUE(states[i]["errors"].empty()) << states[i]["errors"].dump();
    ASSERT_TRUE(states[i]["fly"]["active"].get<bool>());
  }
  const json& texturing = states[0]["texturing"];
  ASSERT_TRUE(texturing["has_model"].get<bool>());
  EXPECT_GE(texturing["planes"].get<int>(), 1);
  EXPECT_EQ(texturing["region_size"].get<int>(), 0);  // no region: every facade plane
  // The path: fly_to put the eye where asked, looking where asked; 20 frames of W at 2 m/s and
  // dt 0.05 s are 2 m along the view, 10 of D 1 m along the right, whatever the real frame rate.
  EXPECT_LT((EyeOf(states[0]["fly"]) - eye).norm(), 1e-6);
  EXPECT_LT((ForwardOf(states[0]["fly"]) - forward).norm(), 1e-6);
  EXPECT_LT((EyeOf(states[1]["fly"]) - (eye + 2.0 * forward)).norm(), 1e-6);
  EXPECT_LT(
      (EyeOf(states[2]["fly"]) - (EyeOf(states[1]["fly"]) + RightOf(states[1]["fly"]))).norm(),
      1e-6);
  // The right-drag turned the view right and up: 60 px right, 20 px up.
  EXPECT_LT(states[2]["fly"]["yaw_rad"].get<double>(),
            states[1]["fly"]["yaw_rad"].get<double>() - 0.1);
  EXPECT_GT(states[2]["fly"]["pitch_rad"].get<double>(),
            states[1]["fly"]["pitch_rad"].get<double>() + 0.03);

  // The same model, made here by the same call with the same options, ray-traced from each pose.
  Result<std::unique_ptr<SpatialDatabase>> db = SpatialDatabase::Open(project_);
  ASSERT_TRUE(db.ok()) << db.error().message;
  TextureOptions options;
  options.texel_size_m = kTexelM;
  Result<TexturedModel> model = TextureRegion(**db, options);
  ASSERT_TRUE(model.ok()) << model.error().message;
  ASSERT_EQ(static_cast<int>(model->planes.size()), texturing["planes"].get<int>());
  const TexturedModelRenderer renderer(*model);
  std::vector<PinholeView> views;
  std::vector<TexturedView> renders;
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 3; ++i) {
    views.push_back(PinholeFromDump(states[i]["fly"]));
    renders.push_back(renderer.Render(views[i].camera, views[i].cam_from_cad));
    frames.push_back(cv::imread(P("f" + std::to_string(i) + ".png")));
    ASSERT_FALSE(frames[i].empty());
    ASSERT_GE(frames[i].cols, views[i].x + views[i].camera.width);
    ASSERT_GE(frames[i].rows, views[i].y + views[i].camera.height);
  }
  for (int i = 0; i < 3; ++i) {
    const Comparison same = Compare(frames[i], views[i], renders[i]);
    EXPECT_GT(same.covered, 0.3) << "frame " << i << ": the facade should fill much of the view";
    EXPECT_GT(same.psnr_db, kMinPsnrDb) << "frame " << i;
    EXPECT_GT(same.stddev, 10.0) << "frame " << i << " is blank";
    EXPECT_GT(same.background, 0.95)
        << "frame " << i << ": outside the model is not the fly-through's sky";
    // Against another pose's render the frame must not pass: the check sees the pose.
    const int j = (i + 1) % 3;
    const Comparison other = Compare(frames[i], views[j], renders[j]);
    EXPECT_LT(other.psnr_db, kMinPsnrDb - 10) << "frame " << i << " against pose " << j;
    std::printf("frame %d: PSNR %.2f dB over %.1f%% of the view (against pose %d: %.2f dB)\n", i,
                same.psnr_db, 100 * same.covered, j, other.psnr_db);
  }

  // T again: the inspection view, with the orbit camera exactly as before the flight.
  const json back = ReadJson("back.json");
  const json orbit = ReadJson("orbit.json");
  EXPECT_FALSE(back["fly"]["active"].get<bool>());
  EXPECT_EQ(back["view_camera"]["view_from_cad"], orbit["view_camera"]["view_from_cad"]);
  const cv::Mat inspection = cv::imread(P("back.png"));
  ASSERT_FALSE(inspection.empty());
  const Comparison not_fly = Compare(inspection, views[2], renders[2]);
  EXPECT_LT(not_fly.psnr_db, kMinPsnrDb - 10) << "the inspection view looks like the fly-through";
  EXPECT_LT(not_fly.background, 0.05) << "the inspection view has the fly-through's sky";
}

// Texturing a project without planes is an error in the window; T then does not fly, and the app
// keeps running and exits on quit.
TEST_F(AppFlyGui, TexturingAProjectWithoutPlanesIsAnErrorInTheWindow) {
  Result<ProjectData> project = LoadProject(project_);
  ASSERT_TRUE(project.ok()) << project.error().message;
  project->planes.clear();
  project->point_plane.clear();
  const fs::path no_planes = dir_ / "no-planes.plumbline";
  RebaseInputPaths(*project, project_, no_planes);
  ASSERT_TRUE(SaveProject(*project, no_planes).ok());
  ASSERT_EQ(RunApp(no_planes,
                   "wait_idle\ntexture\nwait_idle 60\nkey t\nwait_frames 1\ndump_state " +
                       P("state.json") + "\nquit\n",
                   "no-planes"),
            0);
  const json s = ReadJson("state.json");
  ASSERT_TRUE(s["project_open"].get<bool>()) << s["errors"].dump();
  ASSERT_EQ(s["errors"].size(), 1u) << s["errors"].dump();
  const std::string error = s["errors"][0];
  EXPECT_NE(error.find("texture: "), std::string::npos) << error;
  EXPECT_NE(error.find("plumbline planes"), std::string::npos) << error;
  EXPECT_FALSE(s["texturing"]["has_model"].get<bool>());
  EXPECT_FALSE(s["fly"]["active"].get<bool>());
}

}  // namespace
}  // namespace plumbline
