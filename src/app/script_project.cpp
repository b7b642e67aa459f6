#include "script_project.hpp"

#include "file_browser.hpp"

namespace plumbline::app {

std::string CheckOpenRecent(const ScriptCommand& c) {
  if (c.numbers[0] < 0 || c.numbers[0] != static_cast<int>(c.numbers[0]))
    return "open_recent: the index is a whole number >= 0";
  return {};
}

std::string CheckBrowse(const ScriptCommand& c) {
  if (!BrowseFieldFromName(c.args[0]))
    return "browse: field '" + c.args[0] +
           "' is not model, images, map, project, locate_model, locate_images or open";
  return {};
}

std::string CheckRelink(const ScriptCommand& c) {
  if (c.args[0] != "model" && c.args[0] != "images")
    return "relink: '" + c.args[0] + "' is not model or images";
  return {};
}

}  // namespace plumbline::app
