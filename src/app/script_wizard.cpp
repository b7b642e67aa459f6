#include "script_wizard.hpp"

#include <charconv>
#include <iterator>

#include "plumbline/registration/register.hpp"
#include "script_commands.hpp"

namespace plumbline::app {
namespace {

struct WizardActionSyntax {
  const char* word;
  const char* argument;  // as the list of actions shows it
  ScriptCheckFn check;
};

// clang-format off
#define PLUMBLINE_SCRIPT_WIZARD_SYNTAX(word, argument, check, run) {word, argument, check},
constexpr WizardActionSyntax kWizardActions[] = {
    PLUMBLINE_SCRIPT_WIZARD_ACTIONS(PLUMBLINE_SCRIPT_WIZARD_SYNTAX)};
#undef PLUMBLINE_SCRIPT_WIZARD_SYNTAX
// clang-format on

// "run, accept [PATH], ... or cancel".
std::string ListOfActions() {
  std::string list;
  for (std::size_t i = 0; i < std::size(kWizardActions); ++i) {
    if (i > 0) list += i + 1 == std::size(kWizardActions) ? " or " : ", ";
    list += std::string(kWizardActions[i].word) + kWizardActions[i].argument;
  }
  return list;
}

}  // namespace

std::string CheckWizard(const ScriptCommand& c) {
  for (const WizardActionSyntax& action : kWizardActions)
    if (c.args[0] == action.word) return action.check ? action.check(c) : std::string();
  return "wizard: '" + c.args[0] + "' is not " + ListOfActions();
}

std::string CheckWizardNoArgument(const ScriptCommand& c) {
  if (c.args.size() != 1) return "wizard " + c.args[0] + " takes no argument";
  return {};
}

std::string CheckWizardKeyframe(const ScriptCommand& c) {
  if (c.args.size() != 2) return "wizard keyframe: give the keyframe's image or id";
  return {};
}

Result<int> FindKeyframeIndex(const SlamMap& map, const std::string& name_or_id) {
  RegistrationClicks named;
  const char* end = name_or_id.data() + name_or_id.size();
  const auto [stop, error] = std::from_chars(name_or_id.data(), end, named.keyframe);
  const bool an_id = !name_or_id.empty() && error == std::errc() && stop == end;
  if (!an_id) named.image = name_or_id;
  const Result<std::int64_t> id = ResolveClickedKeyframe(named, map);
  if (!id.ok()) return id.error();
  const Keyframe* k = map.FindKeyframe(*id);
  if (!k) return Error{"the map has no keyframe " + std::to_string(*id)};
  return static_cast<int>(k - map.keyframes.data());
}

}  // namespace plumbline::app
