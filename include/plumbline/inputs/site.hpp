// A site folder on disk, as site.json names it (format in docs/synthetic-site.md): the CAD model,
// the keyframe images, the SLAM map and, when the generator wrote it, the exact ground truth.
// Reading a site needs no generator: the workstation and the CLI read sites through this module.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/inputs/site_config.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// What a site folder holds, as read back from site.json and ground_truth.json.
struct SiteWindowTruth {
  std::string element;
  std::array<Eigen::Vector3d, 4> design_corners, asbuilt_corners;  // TL, TR, BR, BL from outside
  double design_width_m = 0, design_height_m = 0, asbuilt_width_m = 0, asbuilt_height_m = 0;
  std::string label;             // within the building, "S1-03"; empty in older sites
  std::string state = "glazed";  // as built: "glazed", "frame" (no glass) or "opening"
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

// The true cam_from_cad of each keyframe of `map`, matched to the site's keyframes by image file
// name (so that another map of the same images, e.g. COLMAP's, is compared keyframe for keyframe);
// identity and *all_found = false for a keyframe the site lacks.
std::vector<Rigid3d> TrueCamFromCadByImage(const Site& site, const SlamMap& map, bool* all_found);

// True map point positions (CAD frame) by point id, from the site's truth file.
Result<std::vector<Eigen::Vector3d>> LoadTrueMapPoints(const Site& site);

}  // namespace plumbline
