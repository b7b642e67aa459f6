#include "site_json.hpp"

namespace plumbline {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json Vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json QuatWxyz(const Eigen::Quaterniond& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }

namespace {
json Corners(const std::array<Eigen::Vector3d, 4>& c) {
  json a = json::array();
  for (const auto& p : c) a.push_back(Vec(p));
  return a;
}
}  // namespace

json GroundTruthJson(const SiteConfig& config, const Camera& camera, const SimulatedMap& sim,
                     const std::vector<FlightPose>& flight, const SynthBuilding& building,
                     const SiteClicks& clicks) {
  json j;
  j["format"] = "plumbline-ground-truth";
  j["version"] = 1;
  j["frames"] =
      "CAD frame: metres, +Y up, x east, z south. Map frame: keyframe 0's camera frame times "
      "map_scale. cad_from_map: x_cad = scale * R * x_map + t. cam_from_cad: x_cam = R x_cad + t.";
  j["cad_from_map"] = {{"scale", sim.cad_from_map.scale},
                       {"rotation_wxyz", QuatWxyz(sim.cad_from_map.rotation)},
                       {"translation", Vec(sim.cad_from_map.translation)}};
  j["camera"] = {{"width", camera.width}, {"height", camera.height}, {"fx", camera.fx},
                 {"fy", camera.fy},       {"cx", camera.cx},         {"cy", camera.cy},
                 {"k1", camera.k1},       {"k2", camera.k2},         {"p1", camera.p1},
                 {"p2", camera.p2},       {"k3", camera.k3}};
  json kfs = json::array();
  for (size_t k = 0; k < flight.size(); ++k) {
    const Rigid3d& p = flight[k].cam_from_cad;
    kfs.push_back({{"id", k},
                   {"image", "images/" + sim.map.keyframes[k].image},
                   {"timestamp", flight[k].timestamp},
                   {"facade", flight[k].facade},
                   {"cam_from_cad",
                    {{"rotation_wxyz", QuatWxyz(p.rotation)}, {"translation", Vec(p.translation)}}},
                   {"centre_in_cad", Vec(p.Center())}});
  }
  j["keyframes"] = kfs;
  json windows = json::array();
  for (const WindowTruth& w : building.windows)
    windows.push_back({{"element", w.element},
                       {"facade", w.facade},
                       {"normal", Vec(w.normal)},
                       {"design_corners", Corners(w.design_corners)},
                       {"asbuilt_corners", Corners(w.asbuilt_corners)},
                       {"design_width_m", w.design_width_m},
                       {"design_height_m", w.design_height_m},
                       {"asbuilt_width_m", w.asbuilt_width_m},
                       {"asbuilt_height_m", w.asbuilt_height_m},
                       {"label", w.label},
                       {"state", w.state}});
  j["windows"] = windows;
  json cad_points = json::array(), pixels = json::array(), pixels_true = json::array();
  for (int i = 0; i < 4; ++i) {
    cad_points.push_back(Vec(clicks.cad_points[i]));
    pixels.push_back(Vec(clicks.pixels[i]));
    pixels_true.push_back(Vec(clicks.pixels_true[i]));
  }
  j["clicks"] = {{"element", clicks.element},
                 {"keyframe", clicks.keyframe},
                 {"second_keyframe", 1},
                 {"cad_points", cad_points},
                 {"pixels", pixels},
                 {"pixels_true", pixels_true},
                 {"click_noise_px", config.click_noise_px},
                 {"note",
                  "cad_points: design corners clicked on the model; pixels: the as-built "
                  "corners clicked in keyframe 0, TL TR BR BL"}};
  j["map"] = {{"points", sim.map.points.size()},     {"observations", sim.map.ObservationCount()},
              {"map_noise", config.map_noise},       {"pose_noise_deg", config.pose_noise_deg},
              {"pose_noise_m", config.pose_noise_m}, {"true_points_file", "truth/map_points.json"}};
  return j;
}

json TrueMapPointsJson(const SimulatedMap& sim) {
  json pts = json::array();
  for (size_t i = 0; i < sim.points_in_cad.size(); ++i) {
    const auto& p = sim.points_in_cad[i];
    pts.push_back({sim.map.points[i].id, p.x(), p.y(), p.z(), sim.reference_depth_m[i]});
  }
  return {{"format", "plumbline-true-map-points"}, {"frame", "cad"}, {"points", pts}};
}

json SiteIndexJson(const SiteConfig& config) {
  return {{"format", "plumbline-site"},
          {"version", 1},
          {"name", config.name},
          {"cad_model", "cad/model.glb"},
          {"cad_model_obj", "cad/model.obj"},
          {"images_dir", "images"},
          {"map_colmap", "map/colmap"},
          {"map_stella", "map/map.msg"},
          {"ground_truth", "ground_truth.json"},
          {"asbuilt_model", "truth/asbuilt.glb"},
          {"map_points_truth", "truth/map_points.json"},
          {"config", "config.json"}};
}

}  // namespace plumbline
