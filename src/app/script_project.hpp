// Script commands of File > New project, the folder browser, Locate... and the wizard's clicks
// file (docs/workstation.md, "Scripts"); played by ScriptPlayer::ExecuteProject
// (script_player_project.cpp). Paths are single words here (no spaces):
//
//   file_new                      File > New project... (opens the window)
//   new_project MODEL IMAGES MAP|colmap PROJECT   fills the window's fields (colmap: the COLMAP
//                                 checkbox), then Create
//   new_project_cancel            the window's Cancel while Create runs
//   browse FIELD [PATH]           a field's "..." browser, at PATH (FIELD: model images map project
//                                 locate_model locate_images)
//   browse_click NAME             a click on an entry (".." goes up): enters a folder, selects a
//   file browse_double NAME            a double-click on an entry: picks a file browse_choose the
//   browser's Choose button relink model|images PATH      Locate...: the moved input is at PATH
//   save_clicks [FILE]            the wizard's Save clicks... (default: beside the project)
//   open_recent I                 the I-th recent project (0 = newest)
//
// and the registration wizard's (played by ScriptPlayer::ExecuteWizard):
//
//   wizard run | accept [PATH] | undo | reset | again | cancel
//   wizard place                  Place excluded keyframes... (the open project's place mode)
//   wizard keyframe NAME|ID       the keyframe the image corners are clicked in (the chooser)
#pragma once

#include <string>

#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"
#include "script.hpp"

namespace plumbline::app {

// Empty when the command's arguments make sense (after the generic count check in ParseScript);
// otherwise why not. Commands that are not these pass.
std::string CheckProjectCommand(const ScriptCommand& command);

// The index into map.keyframes of the keyframe `name_or_id` names: digits are a keyframe id,
// anything else an image (its stored name, or a file name only one keyframe has:
// ResolveClickedKeyframe's rules). Errors say what the map lacks.
Result<int> FindKeyframeIndex(const SlamMap& map, const std::string& name_or_id);

}  // namespace plumbline::app
