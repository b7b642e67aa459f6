#include "script_input.hpp"

#include <GLFW/glfw3.h>

#include <sstream>

namespace plumbline::app {

int MouseButton(const std::vector<std::string>& words) {
  for (const std::string& w : words) {
    if (w == "right") return 1;
    if (w == "middle") return 2;
  }
  return 0;
}

int ParseKey(std::string name, bool* ctrl, bool* shift, bool* alt) {
  for (;;) {
    const auto plus = name.find('+');
    if (plus == std::string::npos || plus + 1 == name.size()) break;
    const std::string mod = name.substr(0, plus);
    if (mod == "ctrl")
      *ctrl = true;
    else if (mod == "shift")
      *shift = true;
    else if (mod == "alt")
      *alt = true;
    else
      return -1;
    name = name.substr(plus + 1);
  }
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
  if (name == "escape") return GLFW_KEY_ESCAPE;
  if (name == "enter") return GLFW_KEY_ENTER;
  if (name == "delete") return GLFW_KEY_DELETE;
  if (name == "backspace") return GLFW_KEY_BACKSPACE;
  if (name == "tab") return GLFW_KEY_TAB;
  if (name == "space") return GLFW_KEY_SPACE;
  return -1;
}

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

std::string CheckMouseButton(const ScriptCommand& c) {
  if (c.args.size() == 1 && c.args[0] != "left" && c.args[0] != "right" && c.args[0] != "middle")
    return "button '" + c.args[0] + "' is not left, right or middle";
  return {};
}

std::string CheckHold(const ScriptCommand& c) {
  const double frames = c.numbers[0];
  if (frames < 1 || frames != static_cast<int>(frames))
    return "hold: frames must be a whole number >= 1";
  if (ParseHoldKeys(c.args[0]).empty()) return "hold: unknown key in '" + c.args[0] + "'";
  return {};
}

}  // namespace plumbline::app
