// Configuration of a synthetic inspection site (`plumbline synth`). Every key is documented in
// docs/synthetic-site.md; presets live in data/presets/<name>.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline {

struct SiteConfig {
  std::string name = "site";
  std::uint64_t seed = 1;

  // Procedural building (ignored for the geometry when `model` is set).
  int storeys = 3;
  int bays = 5;       // window bays along the south and north facades
  int bays_side = 2;  // window bays along the east and west facades
  double storey_height_m = 3.5;
  double bay_width_m = 4.0;
  double wall_thickness_m = 0.3;
  double slab_thickness_m = 0.3;
  double slab_overhang_m = 0.12;
  double column_size_m = 0.5;
  double column_proud_m = 0.25;  // how far columns stand out of the wall face
  double sill_height_m = 0.9;
  double frame_width_m = 0.07;
  double frame_depth_m = 0.1;
  double glass_recess_m = 0.12;  // glass plane behind the wall face
  // Windows: designed vs built (paper section 6: 1.8288 x 1.8288 m designed, 2.01168 m built wide).
  double window_design_width_m = 1.8288;
  double window_design_height_m = 1.8288;
  double window_asbuilt_width_m = 2.01168;
  double window_asbuilt_height_m = 1.8288;
  double window_deviation_m = 0.01;  // per-window sigma on width, height and centre
  // Facades (of "south", "east", "north", "west") that carry windows.
  std::vector<std::string> window_facades = {"south", "east", "north", "west"};

  // How far construction has got (issue 17), per window of the as-built building: "glazed" (frame
  // and glass, as designed), "frame" (the frame without glass) or "opening" (neither: the wall's
  // opening shows the storey behind it). window_states overrides the default per window label
  // ("S1-02": south facade, storey 1, bay 2). window_extra_width_m widens a window as built (a
  // window replaced by a wider one), centred. The CAD model is the same whatever the state.
  std::string window_state_default = "glazed";
  std::map<std::string, std::string> window_states;
  std::map<std::string, double> window_extra_width_m;

  // An existing CAD model used as the as-designed building instead of the procedural one.
  std::string model;
  // With `model`: as-built windows are widened by this ratio plus the per-window deviation.
  double model_window_widen_ratio = 0.1;

  // Camera.
  int image_width = 1920;
  int image_height = 1080;
  double focal_px = 1500;
  double k1 = -0.06, k2 = 0.012;  // mild radial distortion, applied to the images
  int supersample = 2;            // rays per pixel = supersample^2
  int jpeg_quality = 95;

  // Drone flight: serpentine passes along each flight facade, one per height.
  std::vector<std::string> flight_facades = {"south", "east"};
  std::vector<double> pass_standoff_m = {6.0, 9.0, 12.0};  // one pass per entry
  std::vector<double> pass_height_m = {2.0, 5.5, 9.0};
  double keyframe_spacing_m = 1.0;
  double flight_margin_m = 0.5;  // passes extend this far past the facade ends
  double yaw_sway_deg = 12.0;    // the camera swings left/right by up to this much
  double pitch_deg = -4.0;       // looking slightly down

  // A flight of its own over the same building: the random draws after the building (flight,
  // map noise, clicks) start from this seed; 0 = they go on from `seed`'s stream.
  std::uint64_t flight_seed = 0;
  // The light: the sun's direction (towards the sun, CAD frame; normalised) and an exposure
  // factor on every colour.
  std::vector<double> sun_direction = {0.45, 0.75, 0.5};
  double exposure = 1.0;
  // The procedural textures' noise streams: another salt, another building's bricks and concrete
  // (0: every site before issue 17).
  int texture_salt = 0;

  // A construction sequence (issue 17): one flight per stage over the same building, each an
  // object with its "date" (YYYY-MM-DD) and the keys above that change between flights (the
  // window states and widths, flight_seed, the light and the flight path: kStageKeys). Empty: one
  // flight. Kept as each stage's JSON text.
  std::vector<std::string> stages;

  // Simulated SLAM map.
  int corners_per_keyframe = 1500;
  double association_radius_px = 2.0;
  double map_noise = 0.002;      // map point position sigma, relative to its depth
  double map_scale = 0.37;       // map units per metre (monocular SLAM scale is arbitrary)
  double pose_noise_deg = 0.02;  // keyframe orientation sigma (keyframe 0 stays exact)
  double pose_noise_m = 0.003;   // keyframe position sigma, metres
  double click_noise_px = 1.0;   // sigma of the simulated registration clicks
  // Registration clicks target a window whose as-built corners equal its design (an element
  // built to plan); false models an engineer who clicked an as-built window that deviates.
  bool registration_window_as_designed = false;
};

// Parses a config from JSON text; unknown keys and wrong types are errors naming the key.
// `origin` names the file in messages.
Result<SiteConfig> ParseSiteConfig(const std::string& json_text, const std::string& origin);
// Loads a preset by name from data/presets/ (or a config file by path), then applies
// "key=value" overrides (value parsed as JSON, else as a string).
Result<SiteConfig> LoadSiteConfig(const std::string& preset_or_path,
                                  const std::vector<std::string>& overrides);
// The config as JSON (all keys), for site.json and docs.
std::string SiteConfigToJson(const SiteConfig& config);
// Empty when usable; otherwise what is wrong.
std::string ValidateSiteConfig(const SiteConfig& config);

// The keys a stage may set: what may change from one flight of a building to the next.
const std::vector<std::string>& StageKeys();
// The config of stage `index` (0-based): this config with the stage's keys applied and no stages;
// its date in *date. Errors name the stage and the key.
Result<SiteConfig> StageConfig(const SiteConfig& config, std::size_t index, std::string* date);

// Folder with the bundled presets: $PLUMBLINE_DATA/presets, else the source tree's data/presets.
std::filesystem::path PresetDir();

}  // namespace plumbline
