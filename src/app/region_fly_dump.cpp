#include "region_fly_dump.hpp"

namespace plumbline::app {
namespace {

using nlohmann::json;

// Column-major, as state_dump.cpp writes view_camera's: element (row r, column c) at [4 c + r].
json Matrix(const glm::dmat4& m) {
  json out = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out.push_back(m[c][r]);
  return out;
}

}  // namespace

json RegionJson(const AppState& s) {
  json names = json::array(), indices = json::array();
  for (int e : s.region.elements()) {
    indices.push_back(e);
    names.push_back(s.db && e < static_cast<int>(s.db->cad().elements.size())
                        ? s.db->cad().elements[e].name
                        : std::string());
  }
  return {{"elements", names}, {"indices", indices}, {"unsaved", s.region.unsaved()}};
}

json TexturingJson(const AppState& s) {
  const Texturing& t = s.texturing;
  return {{"running", t.running},
          {"stage", t.stage},
          {"done", t.done},
          {"total", t.total},
          {"seconds", t.seconds},
          {"has_model", t.has_model},
          {"planes", t.planes},
          {"failed_planes", t.failed_planes},
          {"atlas", {t.atlas_width, t.atlas_height}},
          {"coverage", t.coverage},
          {"run_seconds", t.run_seconds},
          {"region_size", t.region_size},
          {"texel_size_m", t.texel_size_m},
          {"method", t.paper_method ? "paper" : "ortho"}};
}

json FlyJson(const AppState& s) {
  const FlyCamera& c = s.fly.camera;
  const glm::dvec3& eye = c.eye();
  const ScreenRect& v = s.view3d;
  return {{"active", s.fly.active},
          {"eye", {eye.x, eye.y, eye.z}},
          {"yaw_rad", c.yaw_rad()},
          {"pitch_rad", c.pitch_rad()},
          {"fov_y_rad", c.fov_y_rad()},
          {"near_m", c.near_m()},
          {"far_m", c.far_m()},
          {"speed_m_per_s", s.fly.speed_m_per_s},
          {"fixed_dt_s", s.fly.fixed_dt_s},
          {"viewport", {v.x, v.y, v.width, v.height}},
          {"view_from_cad", Matrix(c.ViewFromCad())},
          {"clip_from_cad", Matrix(c.ClipFromCad(v))}};
}

}  // namespace plumbline::app
