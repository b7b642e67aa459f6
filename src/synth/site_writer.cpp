// GenerateSite: building -> CAD export -> flight -> rendered keyframes -> simulated map ->
// registration clicks -> ground truth, all written into a temporary folder moved into place last.
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/synth/flight.hpp"
#include "plumbline/synth/map_simulator.hpp"
#include "plumbline/synth/renderer.hpp"
#include "plumbline/synth/site.hpp"
#include "plumbline/util/files.hpp"
#include "site_json.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Camera MakeCamera(const SiteConfig& c) {
  Camera cam;
  cam.id = 0;
  cam.width = c.image_width;
  cam.height = c.image_height;
  cam.fx = cam.fy = c.focal_px;
  cam.cx = (c.image_width - 1) / 2.0;
  cam.cy = (c.image_height - 1) / 2.0;
  cam.k1 = c.k1;
  cam.k2 = c.k2;
  return cam;
}

// A corner is usable for a click when it projects inside the image away from the border (room
// for the 11x11 NCC patch) and nothing hides it.
std::optional<Eigen::Vector2d> VisibleCorner(const RayCaster& scene, const Camera& cam,
                                             const Rigid3d& cam_from_cad,
                                             const Eigen::Vector3d& p) {
  const auto px = cam.Project(cam_from_cad * p);
  const double margin = 8;
  if (!px || px->x() < margin || px->y() < margin || px->x() > cam.width - 1 - margin ||
      px->y() > cam.height - 1 - margin)
    return std::nullopt;
  // The image test above stays its own: its far edge, width - 1 - margin, counts as inside, where
  // the visibility test's (Camera::IsInside's) does not.
  if (!Unoccluded(scene, KeyframeView(cam_from_cad, cam), p, {.occlusion_margin_m = 0.01}))
    return std::nullopt;
  return px;
}

// The window whose four as-built corners keyframes 0 and 1 both see, largest in keyframe 0.
int ChooseRegistrationWindow(const SynthBuilding& b, const RayCaster& scene, const Camera& cam,
                             const std::vector<FlightPose>& flight) {
  int best = -1;
  double best_area = 0;
  for (int w = 0; w < static_cast<int>(b.windows.size()); ++w) {
    std::array<Eigen::Vector2d, 4> px0;
    bool ok = true;
    for (int i = 0; i < 4 && ok; ++i) {
      const auto p0 =
          VisibleCorner(scene, cam, flight[0].cam_from_cad, b.windows[w].asbuilt_corners[i]);
      const auto p1 =
          VisibleCorner(scene, cam, flight[1].cam_from_cad, b.windows[w].asbuilt_corners[i]);
      ok = p0 && p1;
      if (ok) px0[i] = *p0;
    }
    if (!ok) continue;
    double area = 0;  // shoelace
    for (int i = 0; i < 4; ++i) {
      const auto& a = px0[i];
      const auto& c = px0[(i + 1) % 4];
      area += a.x() * c.y() - c.x() * a.y();
    }
    area = std::abs(area) / 2;
    if (area > best_area) best_area = area, best = w;
  }
  return best;
}

Status WriteJpeg(const fs::path& path, const RenderedView& view, int quality) {
  cv::Mat bgr(view.height, view.width, CV_8UC3, const_cast<std::uint8_t*>(view.bgr.data()));
  std::vector<uchar> bytes;
  if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    return Error{path.string() + ": JPEG encoding failed"};
  return WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

void ReportProgress(const SynthOptions& options, const std::string& stage, int done, int total) {
  if (options.progress) options.progress(stage, done, total);
}

// The empty `<out_dir>.partial` folder (with images/) the site is written into; an error when
// out_dir holds something and overwrite is off, or the folder cannot be made.
Result<fs::path> MakePartialFolder(const fs::path& out_dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !overwrite && !fs::is_empty(out_dir, ec))
    return Error{out_dir.string() + ": exists and is not empty (use --force to replace it)"};
  const fs::path tmp = out_dir.string() + ".partial";
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp / "images", ec);
  if (ec) return Error{tmp.string() + ": cannot create: " + ec.message()};
  return tmp;
}

// The building, its flight, the as-built scene and the window the registration clicks are on.
// The scene refers to building.asbuilt (RayCaster keeps a reference), so a plan is never moved.
struct SitePlan {
  SynthBuilding building;
  std::vector<FlightPose> flight;
  std::unique_ptr<RayCaster> scene;
  int reg_window = -1;
};

// The engineer registers on an element built to plan: make its as-built equal the design.
void BuildToDesign(const SiteConfig& config, int window, SynthBuilding* building) {
  WindowTruth& w = building->windows[window];
  const auto i = building->design.FindElement(w.element);
  const auto j = building->asbuilt.FindElement(w.element);
  building->asbuilt.elements[*j] = building->design.elements[*i];
  if (config.model.empty() == false) {  // model materials differ from synth materials
    auto& e = building->asbuilt.elements[*j];
    e.triangle_material.assign(e.triangles.size(), static_cast<int>(SynthMaterial::kFrame));
  }
  w.asbuilt_corners = w.design_corners;
  w.asbuilt_width_m = w.design_width_m;
  w.asbuilt_height_m = w.design_height_m;
}

Status PlanSite(const SiteConfig& config, const Camera& camera, std::mt19937_64& rng,
                SitePlan* plan) {
  if (config.model.empty()) {
    plan->building = BuildProceduralBuilding(config, rng);
  } else {
    auto b = BuildFromModel(config, rng);
    if (!b) return b.error();
    plan->building = std::move(*b);
  }
  plan->flight = PlanFlight(config, plan->building.facades);
  if (plan->flight.size() < 2) return Error{"config: the flight has fewer than 2 keyframes"};

  plan->scene = std::make_unique<RayCaster>(plan->building.asbuilt);
  plan->reg_window = ChooseRegistrationWindow(plan->building, *plan->scene, camera, plan->flight);
  if (plan->reg_window < 0)
    return Error{
        "config: no window is seen whole by keyframes 0 and 1; move the first pass "
        "(pass_standoff_m, pass_height_m, flight_margin_m)"};
  if (config.registration_window_as_designed) {
    BuildToDesign(config, plan->reg_window, &plan->building);
    plan->scene = std::make_unique<RayCaster>(plan->building.asbuilt);
  }
  return Ok{};
}

Status ExportCadFiles(const SynthBuilding& building, const fs::path& tmp) {
  for (const auto& [model, name] :
       {std::pair{&building.design, "cad/model.glb"}, std::pair{&building.design, "cad/model.obj"},
        std::pair{&building.asbuilt, "truth/asbuilt.glb"}}) {
    if (auto s = ExportCadModel(*model, tmp / name); !s) return s.error();
  }
  return Ok{};
}

SceneLight LightOf(const SiteConfig& c) {
  SceneLight light;
  light.sun =
      Eigen::Vector3d(c.sun_direction[0], c.sun_direction[1], c.sun_direction[2]).normalized();
  light.exposure = static_cast<float>(c.exposure);
  light.texture_salt = c.texture_salt;
  return light;
}

// Renders each keyframe, writes it as images/kf_NNNN.jpg and hands it to the map simulator.
Status RenderKeyframes(const SiteConfig& config, const SynthOptions& options,
                       const RayCaster& scene, const Camera& camera,
                       const std::vector<FlightPose>& flight, const fs::path& tmp,
                       MapSimulator* simulator) {
  RenderOptions render_options;
  render_options.supersample = config.supersample;
  render_options.threads = options.threads;
  render_options.light = LightOf(config);
  const int n = static_cast<int>(flight.size());
  const ViewRays rays(camera, render_options.supersample, render_options.threads);
  for (int k = 0; k < n; ++k) {
    ReportProgress(options, "keyframes", k, n);
    const RenderedView view = RenderView(scene, rays, flight[k].cam_from_cad, render_options);
    char name[32];
    std::snprintf(name, sizeof name, "kf_%04d.jpg", k);
    if (auto s = WriteJpeg(tmp / "images" / name, view, config.jpeg_quality); !s) return s.error();
    simulator->AddKeyframe(name, flight[k].timestamp, flight[k].cam_from_cad, view);
  }
  ReportProgress(options, "keyframes", n, n);
  return Ok{};
}

// Registration clicks: the user clicks the design corners on the model and the as-built
// corners in keyframe 0 (with click noise).
SiteClicks SimulateClicks(const SiteConfig& config, const Camera& camera,
                          const FlightPose& keyframe0, const WindowTruth& rw,
                          std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  SiteClicks clicks;
  clicks.element = rw.element;
  clicks.keyframe = 0;
  for (int i = 0; i < 4; ++i) {
    clicks.cad_points[i] = rw.design_corners[i];
    clicks.pixels_true[i] = *camera.Project(keyframe0.cam_from_cad * rw.asbuilt_corners[i]);
    clicks.pixels[i] =
        clicks.pixels_true[i] + config.click_noise_px * Eigen::Vector2d(gauss(rng), gauss(rng));
  }
  return clicks;
}

Status WriteTruthFiles(const SiteConfig& config, const Camera& camera, const SimulatedMap& sim,
                       const std::vector<FlightPose>& flight, const SynthBuilding& building,
                       const SiteClicks& clicks, const fs::path& tmp) {
  const json truth = GroundTruthJson(config, camera, sim, flight, building, clicks);
  if (auto s = WriteFileAtomic(tmp / "ground_truth.json", truth.dump(1)); !s) return s.error();
  if (auto s = WriteFileAtomic(tmp / "truth" / "map_points.json", TrueMapPointsJson(sim).dump());
      !s)
    return s.error();
  if (auto s = WriteFileAtomic(tmp / "config.json", SiteConfigToJson(config)); !s) return s.error();
  if (auto s = WriteFileAtomic(tmp / "site.json", SiteIndexJson(config).dump(2)); !s)
    return s.error();
  return Ok{};
}

// Move into place: the old site (if replacing) goes only once the new one is complete.
Status MoveIntoPlace(const fs::path& tmp, const fs::path& out_dir) {
  std::error_code ec;
  if (fs::exists(out_dir, ec)) fs::remove_all(out_dir, ec);
  if (out_dir.has_parent_path()) fs::create_directories(out_dir.parent_path(), ec);
  fs::rename(tmp, out_dir, ec);
  if (ec) return Error{out_dir.string() + ": cannot move the new site into place: " + ec.message()};
  return Ok{};
}

// Removes a partial output folder when it goes out of scope, unless `keep` was set.
struct PartialFolderCleanup {
  fs::path dir;
  bool keep = false;
  ~PartialFolderCleanup() {
    std::error_code e;
    if (!keep) fs::remove_all(dir, e);
  }
};

// A construction sequence: each stage's site generated into flights/<date>/ of one partial folder,
// sequence.json beside them naming each flight's folder, date and window states.
Result<SynthReport> GenerateSequence(const SiteConfig& config, const fs::path& out_dir,
                                     const SynthOptions& options) {
  auto partial = MakePartialFolder(out_dir, options.overwrite);
  if (!partial) return partial.error();
  const fs::path tmp = *partial;
  PartialFolderCleanup cleanup{tmp};
  std::error_code ec;
  fs::remove(tmp / "images", ec);
  SynthReport total;
  total.flights = static_cast<int>(config.stages.size());
  json flights = json::array();
  for (std::size_t i = 0; i < config.stages.size(); ++i) {
    std::string date;
    auto stage = StageConfig(config, i, &date);
    if (!stage) return stage.error();
    SynthOptions one = options;
    one.overwrite = false;
    const std::string prefix =
        "flight " + std::to_string(i + 1) + "/" + std::to_string(config.stages.size()) + " ";
    one.progress = [&](const std::string& what, int done, int n) {
      ReportProgress(options, prefix + what, done, n);
    };
    auto report = GenerateSite(*stage, tmp / "flights" / date, one);
    if (!report)
      return Error{"stage " + std::to_string(i + 1) + " (" + date + "): " + report.error().message};
    total.keyframes += report->keyframes;
    total.map_points += report->map_points;
    total.observations += report->observations;
    total.windows = report->windows;
    total.cad_triangles = report->cad_triangles;
    json states = json::object();
    for (const auto& [label, state] : stage->window_states) states[label] = state;
    flights.push_back({{"date", date},
                       {"folder", "flights/" + date},
                       {"keyframes", report->keyframes},
                       {"window_state_default", stage->window_state_default},
                       {"window_states", states},
                       {"window_extra_width_m", stage->window_extra_width_m}});
  }
  const json index = {
      {"format", "plumbline-sequence"}, {"name", config.name}, {"flights", flights}};
  if (auto s = WriteFileAtomic(tmp / "sequence.json", index.dump(2)); !s) return s.error();
  if (auto s = WriteFileAtomic(tmp / "config.json", SiteConfigToJson(config)); !s) return s.error();
  if (auto s = MoveIntoPlace(tmp, out_dir); !s) return s.error();
  cleanup.keep = true;
  return total;
}

}  // namespace

Result<SynthReport> GenerateSite(const SiteConfig& config, const fs::path& out_dir,
                                 const SynthOptions& options) {
  if (Status s = options.Check(); !s) return s.error();
  if (!config.stages.empty()) {
    if (const std::string why = ValidateSiteConfig(config); !why.empty())
      return Error{"config: " + why};
    const auto t_start = std::chrono::steady_clock::now();
    auto report = GenerateSequence(config, out_dir, options);
    if (report)
      report->seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return report;
  }
  const auto t_start = std::chrono::steady_clock::now();
  if (const std::string why = ValidateSiteConfig(config); !why.empty())
    return Error{"config: " + why};
  auto progress = [&](const std::string& stage, int done, int total) {
    ReportProgress(options, stage, done, total);
  };
  auto partial = MakePartialFolder(out_dir, options.overwrite);
  if (!partial) return partial.error();
  const fs::path tmp = *partial;
  PartialFolderCleanup cleanup{tmp};  // removes the partial folder on any early return

  std::mt19937_64 rng(config.seed);
  progress("building", 0, 1);
  const Camera camera = MakeCamera(config);
  SitePlan plan;
  if (auto s = PlanSite(config, camera, rng, &plan); !s) return s.error();
  // A flight of its own: its draws (map noise, clicks) from its own seed, the building the same.
  if (config.flight_seed != 0) rng.seed(config.flight_seed);
  progress("building", 1, 1);

  progress("cad export", 0, 1);
  if (auto s = ExportCadFiles(plan.building, tmp); !s) return s.error();
  progress("cad export", 1, 1);

  MapSimulator simulator(config, *plan.scene, camera);
  if (auto s = RenderKeyframes(config, options, *plan.scene, camera, plan.flight, tmp, &simulator);
      !s)
    return s.error();

  progress("map", 0, 1);
  SimulatedMap sim = simulator.Finish(rng);
  if (auto s = WriteColmapText(sim.map, tmp / "map" / "colmap"); !s) return s.error();
  if (auto s = WriteStellaMsgpack(sim.map, tmp / "map" / "map.msg"); !s) return s.error();
  progress("map", 1, 1);

  const SiteClicks clicks =
      SimulateClicks(config, camera, plan.flight[0], plan.building.windows[plan.reg_window], rng);
  if (auto s = WriteTruthFiles(config, camera, sim, plan.flight, plan.building, clicks, tmp); !s)
    return s.error();
  if (auto s = MoveIntoPlace(tmp, out_dir); !s) return s.error();
  cleanup.keep = true;

  SynthReport report;
  report.keyframes = static_cast<int>(plan.flight.size());
  report.map_points = sim.map.points.size();
  report.observations = sim.map.ObservationCount();
  report.windows = static_cast<int>(plan.building.windows.size());
  report.cad_triangles = plan.building.design.TriangleCount();
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return report;
}

}  // namespace plumbline
