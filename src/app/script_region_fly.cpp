#include "script_region_fly.hpp"

namespace plumbline::app {

std::string CheckRegionBox(const ScriptCommand& c) {
  if (!c.args.empty() && c.args[0] != "remove")
    return "region_box: '" + c.args[0] + "' is not 'remove'";
  return {};
}

std::string CheckTexture(const ScriptCommand& c) {
  const std::vector<double>& n = c.numbers;
  if (!n.empty() && !(n[0] >= 0.001 && n[0] <= 1))
    return "texture: the texel size is metres, 0.001 .. 1";
  if (!c.args.empty() && c.args[0] != "ortho" && c.args[0] != "paper")
    return "texture: method '" + c.args[0] + "' is not ortho or paper";
  return {};
}

std::string CheckFlyDt(const ScriptCommand& c) {
  if (!(c.numbers[0] >= 0 && c.numbers[0] <= 1)) return "fly_dt: seconds, 0 .. 1";
  return {};
}

std::string CheckFlySpeed(const ScriptCommand& c) {
  if (!(c.numbers[0] > 0)) return "fly_speed: metres per second, > 0";
  return {};
}

std::string CheckFlyTo(const ScriptCommand& c) {
  const double pitch_deg = c.numbers[4];
  if (!(pitch_deg >= -89 && pitch_deg <= 89)) return "fly_to: pitch must be -89 .. 89 degrees";
  return {};
}

}  // namespace plumbline::app
