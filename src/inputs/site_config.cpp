#include "plumbline/inputs/site_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>

#include <nlohmann/json.hpp>

#include "plumbline/project/project.hpp"
#include "plumbline/util/files.hpp"

#ifndef PLUMBLINE_DATA_DIR
#define PLUMBLINE_DATA_DIR "data"
#endif

namespace plumbline {
namespace {

using nlohmann::json;

// One table drives parsing and printing, so a key can't be read without being written.
struct Field {
  std::function<void(const json&, SiteConfig&)> read;
  std::function<json(const SiteConfig&)> write;
};

template <class T>
Field F(T SiteConfig::*member) {
  return {[member](const json& j, SiteConfig& c) { c.*member = j.get<T>(); },
          [member](const SiteConfig& c) { return json(c.*member); }};
}

// Stages are objects in JSON and their text in SiteConfig (the header stays free of JSON).
Field StagesField() {
  return {[](const json& j, SiteConfig& c) {
            c.stages.clear();
            for (const json& stage : j.get<std::vector<json>>()) {
              if (!stage.is_object()) throw json::type_error::create(302, "stage", nullptr);
              c.stages.push_back(stage.dump());
            }
          },
          [](const SiteConfig& c) {
            json stages = json::array();
            for (const std::string& text : c.stages) stages.push_back(json::parse(text));
            return stages;
          }};
}

bool IsWindowState(const std::string& s) { return s == "glazed" || s == "frame" || s == "opening"; }

const std::map<std::string, Field>& Fields() {
  static const std::map<std::string, Field> fields = {
      {"name", F(&SiteConfig::name)},
      {"seed", F(&SiteConfig::seed)},
      {"storeys", F(&SiteConfig::storeys)},
      {"bays", F(&SiteConfig::bays)},
      {"bays_side", F(&SiteConfig::bays_side)},
      {"storey_height_m", F(&SiteConfig::storey_height_m)},
      {"bay_width_m", F(&SiteConfig::bay_width_m)},
      {"wall_thickness_m", F(&SiteConfig::wall_thickness_m)},
      {"slab_thickness_m", F(&SiteConfig::slab_thickness_m)},
      {"slab_overhang_m", F(&SiteConfig::slab_overhang_m)},
      {"column_size_m", F(&SiteConfig::column_size_m)},
      {"column_proud_m", F(&SiteConfig::column_proud_m)},
      {"sill_height_m", F(&SiteConfig::sill_height_m)},
      {"frame_width_m", F(&SiteConfig::frame_width_m)},
      {"frame_depth_m", F(&SiteConfig::frame_depth_m)},
      {"glass_recess_m", F(&SiteConfig::glass_recess_m)},
      {"window_design_width_m", F(&SiteConfig::window_design_width_m)},
      {"window_design_height_m", F(&SiteConfig::window_design_height_m)},
      {"window_asbuilt_width_m", F(&SiteConfig::window_asbuilt_width_m)},
      {"window_asbuilt_height_m", F(&SiteConfig::window_asbuilt_height_m)},
      {"window_deviation_m", F(&SiteConfig::window_deviation_m)},
      {"window_facades", F(&SiteConfig::window_facades)},
      {"window_state_default", F(&SiteConfig::window_state_default)},
      {"window_states", F(&SiteConfig::window_states)},
      {"window_extra_width_m", F(&SiteConfig::window_extra_width_m)},
      {"model", F(&SiteConfig::model)},
      {"model_window_widen_ratio", F(&SiteConfig::model_window_widen_ratio)},
      {"image_width", F(&SiteConfig::image_width)},
      {"image_height", F(&SiteConfig::image_height)},
      {"focal_px", F(&SiteConfig::focal_px)},
      {"k1", F(&SiteConfig::k1)},
      {"k2", F(&SiteConfig::k2)},
      {"supersample", F(&SiteConfig::supersample)},
      {"jpeg_quality", F(&SiteConfig::jpeg_quality)},
      {"flight_facades", F(&SiteConfig::flight_facades)},
      {"pass_standoff_m", F(&SiteConfig::pass_standoff_m)},
      {"pass_height_m", F(&SiteConfig::pass_height_m)},
      {"keyframe_spacing_m", F(&SiteConfig::keyframe_spacing_m)},
      {"flight_margin_m", F(&SiteConfig::flight_margin_m)},
      {"yaw_sway_deg", F(&SiteConfig::yaw_sway_deg)},
      {"pitch_deg", F(&SiteConfig::pitch_deg)},
      {"flight_seed", F(&SiteConfig::flight_seed)},
      {"sun_direction", F(&SiteConfig::sun_direction)},
      {"exposure", F(&SiteConfig::exposure)},
      {"texture_salt", F(&SiteConfig::texture_salt)},
      {"stages", StagesField()},
      {"corners_per_keyframe", F(&SiteConfig::corners_per_keyframe)},
      {"association_radius_px", F(&SiteConfig::association_radius_px)},
      {"map_noise", F(&SiteConfig::map_noise)},
      {"map_scale", F(&SiteConfig::map_scale)},
      {"pose_noise_deg", F(&SiteConfig::pose_noise_deg)},
      {"pose_noise_m", F(&SiteConfig::pose_noise_m)},
      {"click_noise_px", F(&SiteConfig::click_noise_px)},
      {"registration_window_as_designed", F(&SiteConfig::registration_window_as_designed)},
  };
  return fields;
}

Status ApplyKey(const std::string& key, const json& value, SiteConfig& c,
                const std::string& origin) {
  const auto it = Fields().find(key);
  if (it == Fields().end()) return Error{origin + ": unknown key '" + key + "'"};
  try {
    it->second.read(value, c);
  } catch (const json::exception& e) {
    return Error{origin + ": key '" + key + "' has the wrong type (" + value.dump() +
                 "): expected " + it->second.write(SiteConfig{}).type_name()};
  }
  return Ok{};
}

}  // namespace

Result<SiteConfig> ParseSiteConfig(const std::string& json_text, const std::string& origin) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number too large
    return Error{origin + ": not valid JSON: " + e.what()};
  }
  if (!j.is_object()) return Error{origin + ": expected a JSON object of config keys"};
  SiteConfig c;
  for (const auto& [key, value] : j.items()) {
    if (key == "comment" || key.rfind("_", 0) == 0) continue;  // free-text notes in presets
    if (auto s = ApplyKey(key, value, c, origin); !s) return s.error();
  }
  return c;
}

std::filesystem::path PresetDir() {
  if (const char* env = std::getenv("PLUMBLINE_DATA"))
    return std::filesystem::path(env) / "presets";
  return std::filesystem::path(PLUMBLINE_DATA_DIR) / "presets";
}

Result<SiteConfig> LoadSiteConfig(const std::string& preset_or_path,
                                  const std::vector<std::string>& overrides) {
  std::filesystem::path path = preset_or_path;
  if (path.extension() != ".json") path = PresetDir() / (preset_or_path + ".json");
  auto text = ReadFileBytes(path);
  if (!text) {
    if (path.parent_path() == PresetDir())
      return Error{"no preset '" + preset_or_path + "' (looked for " + path.string() + ")"};
    return text.error();
  }
  auto config = ParseSiteConfig(*text, path.string());
  if (!config) return config.error();
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) return Error{"--set " + o + ": expected key=value"};
    const std::string key = o.substr(0, eq), value_text = o.substr(eq + 1);
    json value = json::parse(value_text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) value = value_text;  // a bare word is a string
    if (auto s = ApplyKey(key, value, *config, "--set " + o); !s) return s.error();
  }
  return config;
}

std::string SiteConfigToJson(const SiteConfig& config) {
  json j = json::object();
  for (const auto& [key, field] : Fields()) j[key] = field.write(config);
  return j.dump(2);
}

std::string ValidateSiteConfig(const SiteConfig& c) {
  if (c.storeys < 1 || c.storeys > 60) return "storeys must be in 1..60";
  if (c.bays < 1 || c.bays_side < 1 || c.bays > 200 || c.bays_side > 200)
    return "bays and bays_side must be in 1..200";
  if (c.image_width < 64 || c.image_height < 64 || c.image_width > 8192 || c.image_height > 8192)
    return "image_width and image_height must be in 64..8192";
  if (!(c.focal_px > 0)) return "focal_px must be positive";
  if (c.supersample < 1 || c.supersample > 4) return "supersample must be in 1..4";
  if (c.jpeg_quality < 1 || c.jpeg_quality > 100) return "jpeg_quality must be in 1..100";
  if (c.pass_standoff_m.empty() || c.pass_standoff_m.size() != c.pass_height_m.size())
    return "pass_standoff_m and pass_height_m must be non-empty lists of the same length";
  for (double d : c.pass_standoff_m)
    if (!(d > 0.5)) return "every pass_standoff_m must be > 0.5 m";
  if (!(c.keyframe_spacing_m > 0.05)) return "keyframe_spacing_m must be > 0.05";
  if (!(c.map_scale > 0)) return "map_scale must be positive";
  if (c.map_noise < 0 || c.pose_noise_deg < 0 || c.pose_noise_m < 0 || c.click_noise_px < 0 ||
      c.window_deviation_m < 0)
    return "noise sigmas must be >= 0";
  if (c.corners_per_keyframe < 10) return "corners_per_keyframe must be >= 10";
  const double bay_clear = c.bay_width_m - c.column_size_m;
  if (c.model.empty() && (c.window_asbuilt_width_m + 6 * c.window_deviation_m >= bay_clear ||
                          c.window_design_width_m >= bay_clear))
    return "windows do not fit between the columns: widen bay_width_m";
  if (c.model.empty() && c.sill_height_m + c.window_asbuilt_height_m + 6 * c.window_deviation_m >=
                             c.storey_height_m - c.slab_thickness_m)
    return "windows do not fit in the storey height";
  for (const auto& list : {c.window_facades, c.flight_facades})
    for (const std::string& f : list)
      if (f != "south" && f != "east" && f != "north" && f != "west")
        return "unknown facade '" + f + "' (south, east, north, west)";
  if (c.flight_facades.empty()) return "flight_facades is empty";
  if (!IsWindowState(c.window_state_default))
    return "window_state_default '" + c.window_state_default + "' is not glazed, frame or opening";
  for (const auto& [label, state] : c.window_states)
    if (!IsWindowState(state))
      return "window_states: " + label + " '" + state + "' is not glazed, frame or opening";
  for (const auto& [label, extra] : c.window_extra_width_m)
    if (!(extra > -1 && extra < 1))
      return "window_extra_width_m: " + label + " must be within (-1, 1) m";
  if (c.sun_direction.size() != 3 ||
      !(std::abs(c.sun_direction[0]) + std::abs(c.sun_direction[1]) + std::abs(c.sun_direction[2]) >
        1e-6))
    return "sun_direction must be 3 numbers, not all 0";
  if (!(c.exposure > 0.05 && c.exposure < 5)) return "exposure must be in (0.05, 5)";
  if (c.texture_salt < 0 || c.texture_salt > 1000) return "texture_salt must be in 0..1000";
  if (!c.stages.empty() && !c.model.empty())
    return "stages need the procedural building (no model)";
  if (!c.stages.empty() && c.registration_window_as_designed)
    return "stages set each window's state: registration_window_as_designed cannot be set";
  std::string previous_date;
  for (std::size_t i = 0; i < c.stages.size(); ++i) {
    std::string date;
    auto stage = StageConfig(c, i, &date);
    if (!stage) return stage.error().message;
    if (!IsFlightDate(date))
      return "stage " + std::to_string(i + 1) + ": date '" + date + "' is not YYYY-MM-DD";
    if (date <= previous_date)
      return "stage " + std::to_string(i + 1) + " (" + date +
             "): stages must be in date order, each on its own day";
    previous_date = date;
    if (std::string why = ValidateSiteConfig(*stage); !why.empty())
      return "stage " + std::to_string(i + 1) + " (" + date + "): " + why;
  }
  return "";
}

const std::vector<std::string>& StageKeys() {
  static const std::vector<std::string> keys = {"window_state_default", "window_states",
                                                "window_extra_width_m", "flight_seed",
                                                "sun_direction",        "exposure",
                                                "flight_facades",       "pass_standoff_m",
                                                "pass_height_m",        "keyframe_spacing_m",
                                                "yaw_sway_deg",         "pitch_deg",
                                                "flight_margin_m",      "name"};
  return keys;
}

Result<SiteConfig> StageConfig(const SiteConfig& config, std::size_t index, std::string* date) {
  const std::string name = "stage " + std::to_string(index + 1);
  if (index >= config.stages.size())
    return Error{name + ": there are " + std::to_string(config.stages.size()) + " stages"};
  const json stage = json::parse(config.stages[index]);
  SiteConfig c = config;
  c.stages.clear();
  const auto d = stage.find("date");
  if (d == stage.end() || !d->is_string()) return Error{name + ": needs \"date\": \"YYYY-MM-DD\""};
  *date = d->get<std::string>();
  for (const auto& [key, value] : stage.items()) {
    if (key == "date") continue;
    const auto& allowed = StageKeys();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      return Error{name + " (" + *date + "): '" + key +
                   "' cannot change between flights (the building is the same)"};
    if (auto s = ApplyKey(key, value, c, name); !s) return s.error();
  }
  return c;
}

}  // namespace plumbline
