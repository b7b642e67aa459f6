// Input scripts for plumbline-app --script (docs/workstation.md, "Scripts"): one command a line,
// '#' starts a comment. Mouse commands take screen coordinates (window pixels, y down, fractions
// allowed); the player turns every command into the same mouse, wheel and key state a person
// would produce, frame by frame, and feeds it to ImGui's IO, where the app's handlers read it.
//
//   wait_frames N          wait_idle [SECONDS]       quit
//   move X Y               click X Y [left|right|middle]
//   drag X1 Y1 X2 Y2 [left|right|middle] [FRAMES]   scroll DY
//   key NAME               (escape, enter, delete, f, m, ctrl+s, ...)
//   click_model_element NAME   click where the element's face centre projects in the 3D view
//   click_image U V        aim at image pixel (U, V) in the image panel, click it in the magnifier
//   look_at_element NAME   point the 3D view at the element's outward face (the Focus button)
//   search TEXT            the element search box (name or GlobalId)
//   open PATH              File > Open
//   mode inspect|measure   toggle LAYER on|off    (points frustums edges outline windows snap)
//   show_view I            the I-th thumbnail of the ranked-view strip
//   screenshot PATH        dump_state PATH         reset_frame_times
#pragma once

#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

struct ScriptCommand {
  std::string name;               // the first word
  std::vector<std::string> args;  // the rest; for search/open/screenshot/dump_state one argument
                                  // holding the rest of the line
  std::vector<double> numbers;    // the numeric arguments, parsed
  int line = 0;
};

// Parses and checks every line (command known, argument count and numbers), so that a typo fails
// before the window opens. Errors name the source and the line.
Result<std::vector<ScriptCommand>> ParseScript(const std::string& text, const std::string& source);
Result<std::vector<ScriptCommand>> LoadScript(const std::string& path);

}  // namespace plumbline::app
