#include "script_view.hpp"

namespace plumbline::app {

Mode ModeFromName(const std::string& name) {
  return name == "measure" ? Mode::kMeasure : name == "register" ? Mode::kRegister : Mode::kInspect;
}

bool Layers::*LayerByName(const std::string& name) {
  if (name == "points") return &Layers::points;
  if (name == "frustums") return &Layers::frustums;
  if (name == "edges") return &Layers::edges;
  if (name == "outline") return &Layers::outline;
  if (name == "windows") return &Layers::windows;
  if (name == "snap") return &Layers::corner_snap;
  if (name == "deviation") return &Layers::deviation;
  if (name == "states") return &Layers::states;
  return nullptr;
}

std::string CheckMode(const ScriptCommand& c) {
  const std::string& mode = c.args[0];
  if (mode != "inspect" && mode != "measure" && mode != "register")
    return "mode '" + mode + "' is not inspect, measure or register";
  return {};
}

std::string CheckToggle(const ScriptCommand& c) {
  if (c.args[1] != "on" && c.args[1] != "off")
    return "toggle " + c.args[0] + " '" + c.args[1] + "': expected on or off";
  return {};
}

}  // namespace plumbline::app
