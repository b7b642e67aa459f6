// ScriptPlayer's region, texturing and fly-through commands (script_region_fly.hpp). Marking the
// region goes through the real input path (Shift+click and Shift+drag frames that RegionInput
// reads); held keys reach FlyInput as ImGui key state, frame by frame.
#include <imgui.h>

#include <cmath>

#include "plumbline/spatial/query.hpp"
#include "glm_eigen.hpp"
#include "script_player.hpp"
#include "script_region_fly.hpp"

namespace plumbline::app {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

bool ScriptPlayer::ExecuteRegionFly(const ScriptCommand& cmd, AppState& s, Controller& c) {
  const std::vector<double>& n = cmd.numbers;
  const std::string& name = cmd.name;
  // The command was this file's, though it could not act: the error names the script line.
  auto fail = [&](const std::string& why) {
    Fail(cmd, why, c);
    return true;
  };
  if (name == "region_click") {
    if (!s.db) return fail("no project is open");
    const std::optional<std::size_t> e = s.db->cad().FindElement(cmd.args[0]);
    if (!e) return fail("no element '" + cmd.args[0] + "' in the model");
    const Eigen::Vector3d centre = OutwardFace(*s.db, static_cast<int>(*e)).centre;
    const std::optional<glm::dvec2> at =
        s.camera.ToScreen(Glm(centre), s.view3d);
    if (!at || !s.view3d.Contains(static_cast<float>(at->x), static_cast<float>(at->y)))
      return fail("the element's face centre is outside the 3D view");
    Frame f = current_;
    f.x = static_cast<float>(at->x);
    f.y = static_cast<float>(at->y);
    f.shift = true;
    frames_.push_back(f);
    f.down[0] = true;
    frames_.push_back(f);
    f.down[0] = false;
    frames_.push_back(f);
  } else if (name == "region_box") {
    Frame f = current_;
    f.shift = true;
    f.ctrl = !cmd.args.empty();  // remove
    f.x = static_cast<float>(n[0]);
    f.y = static_cast<float>(n[1]);
    frames_.push_back(f);
    f.down[0] = true;
    frames_.push_back(f);
    const int steps = 8;
    for (int i = 1; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      f.x = static_cast<float>(n[0] + t * (n[2] - n[0]));
      f.y = static_cast<float>(n[1] + t * (n[3] - n[1]));
      frames_.push_back(f);
    }
    f.down[0] = false;
    frames_.push_back(f);
  } else if (name == "region_clear") {
    c.ClearRegion();
  } else if (name == "texture") {
    if (!n.empty()) s.texturing.texel_size_m = n[0];
    if (!cmd.args.empty()) s.texturing.paper_method = cmd.args[0] == "paper";
    if (s.texturing.running) return fail("a texturing run is in progress");
    c.StartTexturing();
  } else if (name == "fly_dt") {
    s.fly.fixed_dt_s = n[0];
  } else if (name == "fly_speed") {
    s.fly.speed_m_per_s = n[0];
  } else if (name == "fly_to") {
    if (!s.fly.active) return fail("not flying (key t, after texture)");
    s.fly.camera.SetPose(glm::dvec3(n[0], n[1], n[2]), n[3] * kDegToRad, n[4] * kDegToRad);
  } else if (name == "hold") {
    const std::vector<int> keys = ParseHoldKeys(cmd.args[0]);
    Frame f = current_;
    f.held = keys;
    for (int i = 0; i < static_cast<int>(n[0]); ++i) frames_.push_back(f);
  } else {
    return false;
  }
  return true;
}

}  // namespace plumbline::app
