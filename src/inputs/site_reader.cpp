// LoadSite: reads site.json and ground_truth.json back into a Site.
#include <map>

#include <nlohmann/json.hpp>

#include "plumbline/inputs/site.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Result<json> ReadJson(const fs::path& path) {
  auto text = ReadFileBytes(path);
  if (!text) return text.error();
  json j = json::parse(*text, nullptr, false);
  if (j.is_discarded()) return Error{path.string() + ": not valid JSON (truncated or corrupt?)"};
  if (!j.is_object()) return Error{path.string() + ": expected a JSON object"};
  return j;
}

Eigen::Vector3d V3(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
Eigen::Vector2d V2(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }
Eigen::Quaterniond Q(const json& j) {
  return Eigen::Quaterniond(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>(),
                            j.at(3).get<double>())
      .normalized();
}
std::array<Eigen::Vector3d, 4> Corners(const json& j) {
  if (j.size() != 4) throw std::out_of_range("expected 4 corners");
  return {V3(j[0]), V3(j[1]), V3(j[2]), V3(j[3])};
}

void ParseGroundTruth(const json& j, Site& s) {
  const json& sim = j.at("cad_from_map");
  s.cad_from_map =
      Sim3d(sim.at("scale").get<double>(), Q(sim.at("rotation_wxyz")), V3(sim.at("translation")));
  const json& c = j.at("camera");
  s.camera.width = c.at("width");
  s.camera.height = c.at("height");
  s.camera.fx = c.at("fx");
  s.camera.fy = c.at("fy");
  s.camera.cx = c.at("cx");
  s.camera.cy = c.at("cy");
  s.camera.k1 = c.at("k1");
  s.camera.k2 = c.at("k2");
  s.camera.p1 = c.at("p1");
  s.camera.p2 = c.at("p2");
  s.camera.k3 = c.at("k3");
  for (const json& k : j.at("keyframes")) {
    SiteKeyframeTruth t;
    t.id = k.at("id");
    t.image = k.at("image");
    t.cam_from_cad = Rigid3d(Q(k.at("cam_from_cad").at("rotation_wxyz")),
                             V3(k.at("cam_from_cad").at("translation")));
    s.keyframes.push_back(t);
  }
  for (const json& w : j.at("windows")) {
    SiteWindowTruth t;
    t.element = w.at("element");
    t.design_corners = Corners(w.at("design_corners"));
    t.asbuilt_corners = Corners(w.at("asbuilt_corners"));
    t.design_width_m = w.at("design_width_m");
    t.design_height_m = w.at("design_height_m");
    t.asbuilt_width_m = w.at("asbuilt_width_m");
    t.asbuilt_height_m = w.at("asbuilt_height_m");
    // Sites written before issue 17 have every window glazed.
    t.state = w.value("state", std::string("glazed"));
    t.label = w.value("label", std::string());
    s.windows.push_back(t);
  }
  const json& k = j.at("clicks");
  s.clicks.element = k.at("element");
  s.clicks.keyframe = k.at("keyframe");
  s.clicks.cad_points = Corners(k.at("cad_points"));
  for (int i = 0; i < 4; ++i) {
    s.clicks.pixels[i] = V2(k.at("pixels").at(i));
    s.clicks.pixels_true[i] = V2(k.at("pixels_true").at(i));
  }
}

}  // namespace

Result<Site> LoadSite(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Error{dir.string() + ": not a site folder (no such folder)"};
  auto index = ReadJson(dir / "site.json");
  if (!index) return index.error();
  Site s;
  s.dir = dir;
  const fs::path index_path = dir / "site.json";
  try {
    if (index->value("format", "") != "plumbline-site")
      return Error{index_path.string() +
                   ": not a plumbline site index (format is not plumbline-site)"};
    s.cad_model = dir / index->at("cad_model").get<std::string>();
    s.images_dir = dir / index->at("images_dir").get<std::string>();
    s.map_colmap = dir / index->at("map_colmap").get<std::string>();
    s.map_stella = dir / index->value("map_stella", "");
    s.asbuilt_model = dir / index->value("asbuilt_model", "");
    s.map_points_truth = dir / index->value("map_points_truth", "");
    if (index->contains("ground_truth"))
      s.ground_truth = dir / index->at("ground_truth").get<std::string>();
  } catch (const json::exception& e) {
    return Error{index_path.string() + ": missing or malformed key: " + e.what()};
  }
  if (auto cfg = ReadFileBytes(dir / "config.json"); cfg) {
    auto parsed = ParseSiteConfig(*cfg, (dir / "config.json").string());
    if (!parsed) return parsed.error();
    s.config = *parsed;
  }
  if (!s.ground_truth.empty() && fs::exists(s.ground_truth, ec)) {
    auto truth = ReadJson(s.ground_truth);
    if (!truth) return truth.error();
    try {
      ParseGroundTruth(*truth, s);
    } catch (const json::exception& e) {
      return Error{s.ground_truth.string() + ": missing or malformed key: " + e.what()};
    } catch (const std::out_of_range& e) {
      return Error{s.ground_truth.string() + ": malformed: " + e.what()};
    }
    s.has_ground_truth = true;
  }
  return s;
}

std::vector<Rigid3d> TrueCamFromCadByImage(const Site& site, const SlamMap& map, bool* all_found) {
  std::map<std::string, Rigid3d> by_name;
  for (const SiteKeyframeTruth& t : site.keyframes)
    by_name[fs::path(t.image).filename().string()] = t.cam_from_cad;
  std::vector<Rigid3d> truth;
  *all_found = true;
  for (const Keyframe& k : map.keyframes) {
    const auto it = by_name.find(fs::path(k.image).filename().string());
    *all_found &= it != by_name.end();
    truth.push_back(it != by_name.end() ? it->second : Rigid3d());
  }
  return truth;
}

Result<std::vector<Eigen::Vector3d>> LoadTrueMapPoints(const Site& site) {
  auto j = ReadJson(site.map_points_truth);
  if (!j) return j.error();
  std::vector<Eigen::Vector3d> points;
  try {
    for (const json& p : j->at("points")) {
      const auto id = p.at(0).get<std::int64_t>();
      if (id < 0) throw std::out_of_range("negative id");
      if (static_cast<size_t>(id) >= points.size())
        points.resize(id + 1, Eigen::Vector3d::Constant(NAN));
      points[id] = {p.at(1).get<double>(), p.at(2).get<double>(), p.at(3).get<double>()};
    }
  } catch (const std::exception& e) {
    return Error{site.map_points_truth.string() + ": malformed: " + e.what()};
  }
  return points;
}

}  // namespace plumbline
