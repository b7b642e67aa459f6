// The window-free rest of src/app: command line, frame statistics, the layout, the outline
// projection, the image panel's pixel mapping and the state dump.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "app_options.hpp"
#include "app_state.hpp"
#include "frame_timer.hpp"
#include "jobs.hpp"
#include "layout.hpp"
#include "outline.hpp"
#include "state_dump.hpp"

namespace plumbline::app {
namespace {

TEST(AppOptions, ParsesEveryOptionAndRefusesNonsense) {
  const Result<AppOptions> o =
      ParseAppOptions({"p.plumbline", "--script", "s.txt", "--screenshot", "a.png", "--dump-state",
                       "d.json", "--size", "1280x720", "--no-vsync"});
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->project, "p.plumbline");
  EXPECT_EQ(o->script, "s.txt");
  EXPECT_EQ(o->screenshot, "a.png");
  EXPECT_EQ(o->dump_state, "d.json");
  EXPECT_EQ(o->width, 1280);
  EXPECT_EQ(o->height, 720);
  EXPECT_FALSE(o->vsync);
  EXPECT_FALSE(ParseAppOptions({"--size", "big"}).ok());
  EXPECT_FALSE(ParseAppOptions({"--size", "100x100"}).ok());
  EXPECT_FALSE(ParseAppOptions({"--script"}).ok());
  EXPECT_FALSE(ParseAppOptions({"a", "b"}).ok());
  EXPECT_EQ(o->point_budget, 100000);  // the default level of detail
  const Result<AppOptions> budget = ParseAppOptions({"--point-budget", "2500"});
  ASSERT_TRUE(budget.ok());
  EXPECT_EQ(budget->point_budget, 2500);
  EXPECT_EQ(ParseAppOptions({"--point-budget", "0"})->point_budget, 0);  // every point
  EXPECT_FALSE(ParseAppOptions({"--point-budget", "-1"}).ok());
  EXPECT_FALSE(ParseAppOptions({"--point-budget", "many"}).ok());
  EXPECT_FALSE(ParseAppOptions({"--point-budget"}).ok());
  const Result<AppOptions> unknown = ParseAppOptions({"--fast"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("--fast"), std::string::npos);
}

TEST(MapPointsDrawn, AtMostTheBudgetAndZeroMeansEveryPoint) {
  EXPECT_EQ(MapPointsDrawn(395423, 100000), 100000u);
  EXPECT_EQ(MapPointsDrawn(4353, 100000), 4353u);
  EXPECT_EQ(MapPointsDrawn(395423, 0), 395423u);
  EXPECT_EQ(MapPointsDrawn(0, 10), 0u);
}

TEST(FrameTimer, MedianAndNearestRankP95) {
  std::vector<double> ms;
  for (int i = 1; i <= 100; ++i) ms.push_back(i);
  const FrameStats s = FrameTimer::Summarise(ms);
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.mean_ms, 50.5);
  EXPECT_DOUBLE_EQ(s.median_ms, 50.5);
  EXPECT_DOUBLE_EQ(s.p95_ms, 95);
  EXPECT_DOUBLE_EQ(s.max_ms, 100);
  EXPECT_EQ(FrameTimer::Summarise({}).count, 0u);
}

TEST(Layout, PanelsTileTheWindowWithoutOverlap) {
  for (const auto& [w, h] : {std::pair{1600.0f, 1000.0f}, {1280.0f, 720.0f}, {640.0f, 480.0f}}) {
    const Layout l = ComputeLayout(w, h);
    const ScreenRect rects[] = {l.left, l.right, l.strip, l.status, l.view3d};
    double area = 0;
    for (const ScreenRect& r : rects) {
      EXPECT_GT(r.width, 0);
      EXPECT_GT(r.height, 0);
      EXPECT_LE(r.x + r.width, w + 1e-3);
      EXPECT_LE(r.y + r.height, h + 1e-3);
      area += r.width * r.height;
    }
    EXPECT_NEAR(area, w * h, 1.0);  // with no overlap, the areas add up to the window
    EXPECT_FLOAT_EQ(l.view3d.x, l.left.width);
    EXPECT_FLOAT_EQ(l.view3d.y + l.view3d.height, l.strip.y);
  }
}

TEST(Outline, SamplesTheProjectedEdgesThroughTheDistortedCamera) {
  Camera camera;
  camera.width = 1280, camera.height = 720, camera.fx = camera.fy = 1000;
  camera.cx = 639.5, camera.cy = 359.5, camera.k1 = -0.06, camera.k2 = 0.012;
  const Rigid3d cam_from_cad(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 5));
  ElementFace face;
  face.corners = {Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(1, 1, 0),
                  Eigen::Vector3d(-1, 1, 0)};
  const std::vector<Eigen::Vector2d> outline = ProjectFaceOutline(camera, cam_from_cad, face, 8);
  ASSERT_EQ(outline.size(), 32u);
  for (int c = 0; c < 4; ++c)
    EXPECT_LT((outline[8 * c] - *camera.Project(cam_from_cad * face.corners[c])).norm(), 1e-12);
  // Barrel distortion bows the edge's midpoint towards the centre, which a straight line misses.
  const Eigen::Vector2d mid = outline[4];
  const Eigen::Vector2d chord = 0.5 * (outline[0] + outline[8]);
  EXPECT_GT(std::abs(mid.y() - chord.y()), 0.05);
  // Behind the camera: nothing to draw.
  EXPECT_TRUE(ProjectFaceOutline(camera, Rigid3d(Eigen::Quaterniond::Identity(), {0, 0, -5}), face)
                  .empty());
}

TEST(ImageView, ScreenAndPixelMapBothWaysAndTheMagnifierMagnifies) {
  ImageView v;
  v.zoom = 0.5f;
  v.origin = {900, 100};
  const Eigen::Vector2d px(123.25, 45.5);
  EXPECT_LT((v.PixelFromScreen(v.ScreenFromPixel(px)) - px).norm(), 1e-12);
  EXPECT_LT((v.ScreenFromPixel({-0.5, -0.5}) - v.origin).norm(), 1e-12);  // the top-left edge
  v.magnifier = {1000, 700, 200, 200};
  v.magnifier_px = {640, 360};
  v.magnification = 8;
  EXPECT_LT((v.MagnifierFromPixel({640, 360}) - Eigen::Vector2d(1100, 800)).norm(), 1e-12);
  // One screen pixel in the magnifier is an eighth of an image pixel.
  EXPECT_LT((v.PixelFromMagnifier({1101, 800}) - Eigen::Vector2d(640.125, 360)).norm(), 1e-12);
}

TEST(StateDump, HoldsWhatTheTestsRead) {
  AppState s;
  s.mode = Mode::kMeasure;
  s.project_path = "p.plumbline";
  s.errors = {"p.plumbline: file not found"};
  s.view3d = {300, 0, 600, 500};
  ProjectMeasurement m;
  m.id = 3, m.keyframe_id = 7, m.distance_m = 2.0117, m.sigma_m = 0.002;
  s.measurements = {m};
  const nlohmann::json j = nlohmann::json::parse(DumpStateJson(s));
  EXPECT_EQ(j["mode"], "measure");
  EXPECT_EQ(j["project"], "p.plumbline");
  EXPECT_FALSE(j["project_open"].get<bool>());
  EXPECT_TRUE(j["selection"].is_null());
  EXPECT_EQ(j["errors"][0], "p.plumbline: file not found");
  EXPECT_EQ(j["measurements"][0]["distance_m"], 2.0117);
  EXPECT_EQ(j["view_camera"]["clip_from_cad"].size(), 16u);
  EXPECT_EQ(j["view_camera"]["viewport"][2], 600);
}

}  // namespace
}  // namespace plumbline::app

// A cancelled run's result never lands (a stale image, texture or registration after another
// project opened), and the job can start again at once.
TEST(AppJob, CancelledRunsNeverLand) {
  std::atomic<bool> release{false};
  plumbline::app::Job<int> job;
  std::atomic<bool> finished{false};
  job.Start("slow", [&release, &finished]() -> plumbline::Result<int> {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    finished = true;
    return 1;
  });
  EXPECT_TRUE(job.busy());
  job.Cancel();
  EXPECT_FALSE(job.busy());
  release = true;
  // The cancelled run has really finished (its result is there to be dropped) before the poll.
  for (int i = 0; i < 5000 && !finished; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(finished);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));  // past the result's hand-over
  EXPECT_FALSE(job.Poll().has_value());
  job.Start("fast", []() -> plumbline::Result<int> { return 2; });
  std::optional<plumbline::Result<int>> r;
  for (int i = 0; i < 2000 && !r; ++i) {
    r = job.Poll();
    if (!r) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->ok());
  EXPECT_EQ(r->value(), 2);
}
