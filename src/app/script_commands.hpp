// Every script command, declared once: its name, the arguments the parser accepts, a check of
// what the counts cannot say, and the function the player runs (what each one does, for a
// script's author: docs/workstation.md, "Scripts"). ParseScript (script.cpp) reads the first
// three columns, ScriptPlayer (script_player.cpp) the name and the run function. The table is a
// macro so that the parser, which the window-free tests link, never refers to the run functions,
// which need the window's Controller.
//
// To add a command:
//   1. a row in its concept's group below: COMMAND(name, arguments, check, run);
//      arguments: Args(min numbers, max numbers, min words, max words) or kRestOfLine (the rest of
//      the line as one word, so that names and paths may hold spaces); numbers come first, a word
//      may sit among them (a button name);
//   2. the check, when the counts are not enough: `std::string Check...(const ScriptCommand&)`
//      in the concept's script_<concept>.{hpp,cpp} (empty: fine, else why not; ParseScript adds
//      the source and line), or nullptr;
//   3. the run function `void Run...(const ScriptCommand&, ScriptContext&)` in the concept's
//      script_player_<concept>.cpp; its declaration comes from this table (script_context.hpp).
//      It reads the state and changes it only through the Controller;
//   4. its line in docs/workstation.md, "Scripts", and a parse test in tests/app/script*_test.cpp.
// The wizard's actions (`wizard run`, ...) are a table of their own below, built the same way.
#pragma once

#include <string>

#include "script.hpp"

namespace plumbline::app {

// How a command's arguments are read.
struct ScriptArgs {
  int min_numbers = 0, max_numbers = 0;  // leading numeric arguments
  int min_words = 0, max_words = 0;      // words after them (-1: the rest of the line as one word)
};
constexpr ScriptArgs Args(int min_numbers, int max_numbers, int min_words, int max_words) {
  return {min_numbers, max_numbers, min_words, max_words};
}
constexpr ScriptArgs kNoArgs = Args(0, 0, 0, 0);
constexpr ScriptArgs kRestOfLine = Args(0, 0, -1, -1);

// Empty when the command's arguments make sense (after the count check), otherwise why not.
using ScriptCheckFn = std::string (*)(const ScriptCommand& command);

// clang-format off
#define PLUMBLINE_SCRIPT_COMMANDS(COMMAND)                                                         \
  /* Pacing and output (script_session.hpp, script_player_session.cpp). */                         \
  COMMAND("wait_frames", Args(1, 1, 0, 0), CheckWaitFrames, RunWaitFrames)                         \
  COMMAND("wait_idle", Args(0, 1, 0, 0), nullptr, RunWaitIdle)                                     \
  COMMAND("wait_file", kRestOfLine, nullptr, RunWaitFile)                                          \
  COMMAND("screenshot", kRestOfLine, nullptr, RunScreenshot)                                       \
  COMMAND("dump_state", kRestOfLine, nullptr, RunDumpState)                                        \
  COMMAND("reset_frame_times", kNoArgs, nullptr, RunResetFrameTimes)                               \
  COMMAND("quit", kNoArgs, nullptr, RunQuit)                                                       \
  /* The mouse and the keys, as a person's (script_input.hpp, script_player_input.cpp). */         \
  COMMAND("move", Args(2, 2, 0, 0), nullptr, RunMove)                                              \
  COMMAND("click", Args(2, 2, 0, 1), CheckMouseButton, RunClick)                                   \
  COMMAND("drag", Args(4, 5, 0, 1), CheckMouseButton, RunDrag)                                     \
  COMMAND("scroll", Args(1, 1, 0, 0), nullptr, RunScroll)                                          \
  COMMAND("key", Args(0, 0, 1, 1), nullptr, RunKey)                                                \
  COMMAND("hold", Args(1, 1, 1, 1), CheckHold, RunHold)                                            \
  /* The 3D view: mode, layers, camera (script_view.hpp, script_player_view.cpp). */               \
  COMMAND("mode", Args(0, 0, 1, 1), CheckMode, RunMode)                                            \
  COMMAND("toggle", Args(0, 0, 2, 2), CheckToggle, RunToggle)                                      \
  COMMAND("look_at_element", kRestOfLine, nullptr, RunLookAtElement)                               \
  /* Querying the model and the selection (script_player_query.cpp). */                            \
  COMMAND("click_model_element", kRestOfLine, nullptr, RunClickModelElement)                       \
  COMMAND("search", kRestOfLine, nullptr, RunSearch)                                               \
  /* Keyframes and measuring on them (script_player_keyframes.cpp). */                             \
  COMMAND("show_view", Args(1, 1, 0, 0), nullptr, RunShowView)                                     \
  COMMAND("click_image", Args(2, 2, 0, 0), nullptr, RunClickImage)                                 \
  /* Projects and files (script_project.hpp, script_player_project.cpp). */                        \
  COMMAND("open", kRestOfLine, nullptr, RunOpen)                                                   \
  COMMAND("open_recent", Args(1, 1, 0, 0), CheckOpenRecent, RunOpenRecent)                         \
  COMMAND("file_new", kNoArgs, nullptr, RunFileNew)                                                \
  COMMAND("new_project", Args(0, 0, 4, 4), nullptr, RunNewProject)                                 \
  COMMAND("new_project_cancel", kNoArgs, nullptr, RunNewProjectCancel)                             \
  COMMAND("browse", Args(0, 0, 1, 2), CheckBrowse, RunBrowse)                                      \
  COMMAND("browse_click", kRestOfLine, nullptr, RunBrowseClick)                                    \
  COMMAND("browse_double", kRestOfLine, nullptr, RunBrowseDouble)                                  \
  COMMAND("browse_choose", kNoArgs, nullptr, RunBrowseChoose)                                      \
  COMMAND("relink", Args(0, 0, 2, 2), CheckRelink, RunRelink)                                      \
  /* The registration wizard (script_wizard.hpp, script_player_wizard.cpp). */                     \
  COMMAND("open_site", kRestOfLine, nullptr, RunOpenSite)                                          \
  COMMAND("click_model_point", Args(3, 3, 0, 0), nullptr, RunClickModelPoint)                      \
  COMMAND("wizard", Args(0, 0, 1, 2), CheckWizard, RunWizard)                                      \
  COMMAND("save_clicks", Args(0, 0, 0, 1), nullptr, RunSaveClicks)                                 \
  /* Region, texturing, fly-through (script_region_fly.hpp, script_player_region_fly.cpp). */      \
  COMMAND("region_click", kRestOfLine, nullptr, RunRegionClick)                                    \
  COMMAND("region_box", Args(4, 4, 0, 1), CheckRegionBox, RunRegionBox)                            \
  COMMAND("region_clear", kNoArgs, nullptr, RunRegionClear)                                        \
  COMMAND("texture", Args(0, 1, 0, 1), CheckTexture, RunTexture)                                   \
  COMMAND("fly_dt", Args(1, 1, 0, 0), CheckFlyDt, RunFlyDt)                                        \
  COMMAND("fly_speed", Args(1, 1, 0, 0), CheckFlySpeed, RunFlySpeed)                               \
  COMMAND("fly_to", Args(5, 5, 0, 0), CheckFlyTo, RunFlyTo)                                        \
  /* Findings: Inspect all, exports, BCF read back, the element browser (script_inspect.hpp, */    \
  /* script_player_inspect.cpp). */                                                                \
  COMMAND("inspect_all", Args(0, 1, 0, 0), CheckInspectAll, RunInspectAll)                         \
  COMMAND("export_bcf", Args(0, 0, 0, 1), CheckExportBcf, RunExportBcf)                            \
  COMMAND("export_report", kNoArgs, nullptr, RunExportReport)                                      \
  COMMAND("open_bcf", kRestOfLine, nullptr, RunOpenBcf)                                            \
  COMMAND("drop", kRestOfLine, nullptr, RunDrop)                                                   \
  COMMAND("bcf_topic", Args(1, 1, 0, 0), CheckBcfTopic, RunBcfTopic)                               \
  COMMAND("elements_search", kRestOfLine, nullptr, RunElementsSearch)                              \
  COMMAND("elements_clear", kNoArgs, nullptr, RunElementsClear)                                    \
  COMMAND("elements_filter", Args(0, 0, 1, 1), CheckElementsFilter, RunElementsFilter)             \
  COMMAND("elements_choose", kRestOfLine, nullptr, RunElementsChoose)                             \
  /* Flights over time (script_player_flights.cpp): flight N|DATE|latest, window_states, */       \
  /* flight_change N (the Nth change listed at the chosen flight, from 0). */                     \
  COMMAND("flight", Args(0, 0, 1, 1), nullptr, RunFlight)                                          \
  COMMAND("window_states", kNoArgs, nullptr, RunWindowStates)                                      \
  COMMAND("flight_change", Args(1, 1, 0, 0), nullptr, RunFlightChange)

// `wizard ACTION [ARG]`: ACTION(word, its argument as the error message lists it, check of the
// argument count or nullptr, run). The order is the order of that list.
#define PLUMBLINE_SCRIPT_WIZARD_ACTIONS(ACTION)                                                    \
  ACTION("run", "", CheckWizardNoArgument, RunWizardActionRun)                                     \
  ACTION("accept", " [PATH]", nullptr, RunWizardActionAccept)                                      \
  ACTION("undo", "", CheckWizardNoArgument, RunWizardActionUndo)                                   \
  ACTION("reset", "", CheckWizardNoArgument, RunWizardActionReset)                                 \
  ACTION("again", "", CheckWizardNoArgument, RunWizardActionAgain)                                 \
  ACTION("place", "", CheckWizardNoArgument, RunWizardActionPlace)                                 \
  ACTION("keyframe", " NAME", CheckWizardKeyframe, RunWizardActionKeyframe)                        \
  ACTION("cancel", "", CheckWizardNoArgument, RunWizardActionCancel)
// clang-format on

}  // namespace plumbline::app
