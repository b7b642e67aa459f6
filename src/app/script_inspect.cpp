#include "script_inspect.hpp"

#include "element_browser.hpp"

namespace plumbline::app {

std::string CheckInspectAll(const ScriptCommand& c) {
  if (!c.numbers.empty() && (c.numbers[0] < 0 || c.numbers[0] > 1))
    return "inspect_all: the tolerance is in metres, 0 to 1";
  return {};
}

std::string CheckExportBcf(const ScriptCommand& c) {
  if (!c.args.empty() && c.args[0] != "all")
    return "export_bcf: '" + c.args[0] + "' is not 'all' (a topic for every measured window)";
  return {};
}

std::string CheckBcfTopic(const ScriptCommand& c) {
  if (c.numbers[0] < 0 || c.numbers[0] != static_cast<int>(c.numbers[0]))
    return "bcf_topic: the topic index is a whole number >= 0";
  return {};
}

std::string CheckElementsFilter(const ScriptCommand& c) {
  if (!ElementFilterFromName(c.args[0]))
    return "elements_filter: '" + c.args[0] + "' is not all, flagged, measured or not_seen";
  return {};
}

}  // namespace plumbline::app
