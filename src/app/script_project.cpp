#include "script_project.hpp"

#include <algorithm>
#include <charconv>
#include <iterator>

#include "file_browser.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline::app {

std::string CheckProjectCommand(const ScriptCommand& c) {
  if (c.name == "browse" && !BrowseFieldFromName(c.args[0]))
    return "browse: field '" + c.args[0] +
           "' is not model, images, map, project, locate_model or locate_images";
  if (c.name == "relink" && c.args[0] != "model" && c.args[0] != "images")
    return "relink: '" + c.args[0] + "' is not model or images";
  if (c.name == "wizard") {
    static const char* const kWhat[] = {"run", "accept", "undo", "reset", "again", "place", "keyframe", "cancel"};
    if (std::find(std::begin(kWhat), std::end(kWhat), c.args[0]) == std::end(kWhat))
      return "wizard: '" + c.args[0] + "' is not run, accept [PATH], undo, reset, again, place, keyframe NAME or cancel";
    if (c.args[0] == "keyframe" && c.args.size() != 2) return "wizard keyframe: give the keyframe's image or id";
    if (c.args[0] != "keyframe" && c.args[0] != "accept" && c.args.size() != 1)
      return "wizard " + c.args[0] + " takes no argument";
  }
  if (c.name == "open_recent" &&
      (c.numbers[0] < 0 || c.numbers[0] != static_cast<int>(c.numbers[0])))
    return "open_recent: the index is a whole number >= 0";
  return {};
}

Result<int> FindKeyframeIndex(const SlamMap& map, const std::string& name_or_id) {
  RegistrationClicks named;
  const char* end = name_or_id.data() + name_or_id.size();
  const auto [stop, error] = std::from_chars(name_or_id.data(), end, named.keyframe);
  if (name_or_id.empty() || error != std::errc() || stop != end) named.image = name_or_id;  // not an id
  const Result<std::int64_t> id = ResolveClickedKeyframe(named, map);
  if (!id.ok()) return id.error();
  const Keyframe* k = map.FindKeyframe(*id);
  if (!k) return Error{"the map has no keyframe " + std::to_string(*id)};
  return static_cast<int>(k - map.keyframes.data());
}

}  // namespace plumbline::app
