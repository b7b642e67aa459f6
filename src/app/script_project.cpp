#include "script_project.hpp"

#include "file_browser.hpp"

namespace plumbline::app {

std::string CheckProjectCommand(const ScriptCommand& c) {
  if (c.name == "browse" && !BrowseFieldFromName(c.args[0]))
    return "browse: field '" + c.args[0] +
           "' is not model, images, map, project, locate_model or locate_images";
  if (c.name == "relink" && c.args[0] != "model" && c.args[0] != "images")
    return "relink: '" + c.args[0] + "' is not model or images";
  if (c.name == "open_recent" &&
      (c.numbers[0] < 0 || c.numbers[0] != static_cast<int>(c.numbers[0])))
    return "open_recent: the index is a whole number >= 0";
  return {};
}

}  // namespace plumbline::app
