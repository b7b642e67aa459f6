// The script's registration-wizard commands (script_commands.hpp; played by
// script_player_wizard.cpp): open_site, click_model_point, save_clicks and `wizard ACTION [ARG]`,
// whose actions are the table PLUMBLINE_SCRIPT_WIZARD_ACTIONS.
#pragma once

#include <string>

#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"
#include "script.hpp"

namespace plumbline::app {

// The checks of script_commands.hpp: empty when the arguments make sense, else why not.
// CheckWizard: the action is known, then the action's own check.
std::string CheckWizard(const ScriptCommand& command);
std::string CheckWizardNoArgument(const ScriptCommand& command);  // run, undo, ...
std::string CheckWizardKeyframe(const ScriptCommand& command);    // keyframe NAME|ID

// The index into map.keyframes of the keyframe `name_or_id` names: digits are a keyframe id,
// anything else an image (its stored name, or a file name only one keyframe has:
// ResolveClickedKeyframe's rules). Errors say what the map lacks.
Result<int> FindKeyframeIndex(const SlamMap& map, const std::string& name_or_id);

}  // namespace plumbline::app
