#include "script_region_fly.hpp"

#include <GLFW/glfw3.h>

#include <sstream>

namespace plumbline::app {

std::vector<int> ParseHoldKeys(const std::string& keys) {
  std::vector<int> out;
  std::istringstream in(keys);
  for (std::string k; std::getline(in, k, ',');) {
    int code = -1;
    if (k.size() == 1 && k[0] >= 'a' && k[0] <= 'z') code = GLFW_KEY_A + (k[0] - 'a');
    if (k.size() == 1 && k[0] >= '0' && k[0] <= '9') code = GLFW_KEY_0 + (k[0] - '0');
    if (k == "space") code = GLFW_KEY_SPACE;
    if (k == "plus") code = GLFW_KEY_EQUAL;  // the + key of a US layout
    if (k == "minus") code = GLFW_KEY_MINUS;
    if (code < 0) return {};
    out.push_back(code);
  }
  return out;
}

std::string CheckRegionFlyCommand(const ScriptCommand& c) {
  const std::vector<double>& n = c.numbers;
  if (c.name == "region_box" && !c.args.empty() && c.args[0] != "remove")
    return "region_box: '" + c.args[0] + "' is not 'remove'";
  if (c.name == "texture") {
    if (!n.empty() && !(n[0] >= 0.001 && n[0] <= 1))
      return "texture: the texel size is metres, 0.001 .. 1";
    if (!c.args.empty() && c.args[0] != "ortho" && c.args[0] != "paper")
      return "texture: method '" + c.args[0] + "' is not ortho or paper";
  }
  if (c.name == "fly_dt" && !(n[0] >= 0 && n[0] <= 1)) return "fly_dt: seconds, 0 .. 1";
  if (c.name == "fly_speed" && !(n[0] > 0)) return "fly_speed: metres per second, > 0";
  if (c.name == "fly_to" && !(n[4] >= -89 && n[4] <= 89))
    return "fly_to: pitch must be -89 .. 89 degrees";
  if (c.name == "hold") {
    if (n[0] < 1 || n[0] != static_cast<int>(n[0]))
      return "hold: frames must be a whole number >= 1";
    if (ParseHoldKeys(c.args[0]).empty()) return "hold: unknown key in '" + c.args[0] + "'";
  }
  return {};
}

}  // namespace plumbline::app
