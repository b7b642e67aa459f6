// Input scripts for plumbline-app --script (docs/workstation.md, "Scripts"): one command a line,
// '#' starts a comment. Mouse commands take screen coordinates (window pixels, y down, fractions
// allowed); the player turns every command into the same mouse, wheel and key state a person
// would produce, frame by frame, and feeds it to ImGui's IO, where the app's handlers read it.
// The commands and their arguments: script_commands.hpp, one table.
#pragma once

#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

struct ScriptCommand {
  std::string name;               // the first word
  std::vector<std::string> args;  // the rest; for a command that takes the rest of the line
                                  // (search, open, screenshot, ...) one argument holding it
  std::vector<double> numbers;    // the numeric arguments, parsed
  int line = 0;
};

// Parses and checks every line (command known, argument count and numbers, the command's own
// check), so that a typo fails before the window opens. Errors name the source and the line.
Result<std::vector<ScriptCommand>> ParseScript(const std::string& text, const std::string& source);
Result<std::vector<ScriptCommand>> LoadScript(const std::string& path);

}  // namespace plumbline::app
