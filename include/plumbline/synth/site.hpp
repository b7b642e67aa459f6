// A synthetic inspection site on disk: the CAD model, the keyframe images, the SLAM map and the
// exact ground truth, named by site.json (format in docs/synthetic-site.md).
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/synth/site_config.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// Called as work progresses: stage name, items done, items in the stage.
using ProgressFn = std::function<void(const std::string& stage, int done, int total)>;

struct SynthOptions {
  bool overwrite = false;  // replace an existing site folder
  int threads = 0;         // render threads, 0 = all
  ProgressFn progress;
};

struct SynthReport {
  int keyframes = 0;
  std::size_t map_points = 0;
  std::size_t observations = 0;
  int windows = 0;
  std::size_t cad_triangles = 0;
  double seconds = 0;
};

// Generates the site into `out_dir`. Everything is written into a temporary folder beside it
// and moved into place at the end, so that a failed run never leaves a half-written site.
Result<SynthReport> GenerateSite(const SiteConfig& config, const std::filesystem::path& out_dir,
                                 const SynthOptions& options = {});

// What a site folder holds, as read back from site.json and ground_truth.json.
struct SiteWindowTruth {
  std::string element;
  std::array<Eigen::Vector3d, 4> design_corners, asbuilt_corners;  // TL, TR, BR, BL from outside
  double design_width_m = 0, design_height_m = 0, asbuilt_width_m = 0, asbuilt_height_m = 0;
};
struct SiteClicks {
  std::string element;
  int keyframe = 0;
  std::array<Eigen::Vector3d, 4> cad_points;
  std::array<Eigen::Vector2d, 4> pixels;       // with click noise
  std::array<Eigen::Vector2d, 4> pixels_true;  // noise-free
};
struct SiteKeyframeTruth {
  std::int64_t id = 0;
  std::string image;  // relative to the site folder
  Rigid3d cam_from_cad;
};
struct Site {
  std::filesystem::path dir;
  std::filesystem::path cad_model, images_dir, map_colmap, map_stella, ground_truth, asbuilt_model,
      map_points_truth;
  SiteConfig config;
  bool has_ground_truth = false;
  Sim3d cad_from_map;
  Camera camera;
  std::vector<SiteKeyframeTruth> keyframes;
  std::vector<SiteWindowTruth> windows;
  SiteClicks clicks;
};

// Reads site.json (and ground_truth.json when present); errors name the file and the key.
Result<Site> LoadSite(const std::filesystem::path& dir);

// Per site.windows entry: whether some keyframe's true pose shows the as-built window whole — its
// four corners and centre project inside the image, each unoccluded in the as-built scene.
Result<std::vector<bool>> WindowsSeenWhole(const Site& site);

// True map point positions (CAD frame) by point id, from the site's truth file.
Result<std::vector<Eigen::Vector3d>> LoadTrueMapPoints(const Site& site);

}  // namespace plumbline
