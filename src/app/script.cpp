#include "script.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "script_project.hpp"
#include "script_region_fly.hpp"

namespace plumbline::app {
namespace {

// How a command's arguments are read.
struct Syntax {
  int min_numbers, max_numbers;  // leading numeric arguments
  int min_words, max_words;      // words after them (-1: the rest of the line as one word)
};

const std::map<std::string, Syntax>& Commands() {
  static const std::map<std::string, Syntax> kCommands = {
      {"wait_frames", {1, 1, 0, 0}},   {"wait_idle", {0, 1, 0, 0}},
      {"quit", {0, 0, 0, 0}},          {"move", {2, 2, 0, 0}},
      {"click", {2, 2, 0, 1}},         {"drag", {4, 5, 0, 1}},
      {"scroll", {1, 1, 0, 0}},        {"key", {0, 0, 1, 1}},
      {"click_model_element", {0, 0, -1, -1}},
      {"click_image", {2, 2, 0, 0}},   {"look_at_element", {0, 0, -1, -1}},
      {"search", {0, 0, -1, -1}},      {"open", {0, 0, -1, -1}},
      {"mode", {0, 0, 1, 1}},          {"toggle", {0, 0, 2, 2}},
      {"show_view", {1, 1, 0, 0}},     {"screenshot", {0, 0, -1, -1}},
      {"dump_state", {0, 0, -1, -1}},  {"reset_frame_times", {0, 0, 0, 0}},
      {"open_site", {0, 0, -1, -1}},   {"click_model_point", {3, 3, 0, 0}},
      {"wizard", {0, 0, 1, 2}},
      // The inspection region, texturing, the fly-through (script_region_fly.hpp).
      {"region_click", {0, 0, -1, -1}}, {"region_box", {4, 4, 0, 1}},
      {"region_clear", {0, 0, 0, 0}},  {"texture", {0, 1, 0, 1}},
      {"fly_dt", {1, 1, 0, 0}},        {"fly_speed", {1, 1, 0, 0}},
      {"fly_to", {5, 5, 0, 0}},        {"hold", {1, 1, 1, 1}},
      // New project, the browser, Locate, the clicks file (script_project.hpp).
      {"file_new", {0, 0, 0, 0}},      {"new_project", {0, 0, 4, 4}},
      {"new_project_cancel", {0, 0, 0, 0}},
      {"browse", {0, 0, 1, 2}},        {"browse_click", {0, 0, -1, -1}},
      {"browse_double", {0, 0, -1, -1}}, {"browse_choose", {0, 0, 0, 0}},
      {"relink", {0, 0, 2, 2}},        {"save_clicks", {0, 0, 0, 1}},
      {"open_recent", {1, 1, 0, 0}},
  };
  return kCommands;
}

bool ParseNumber(const std::string& word, double* out) {
  std::istringstream in(word);
  in >> *out;
  return in && in.peek() == std::char_traits<char>::eof();
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool IsButton(const std::string& w) { return w == "left" || w == "right" || w == "middle"; }

}  // namespace

Result<std::vector<ScriptCommand>> ParseScript(const std::string& text, const std::string& source) {
  std::vector<ScriptCommand> commands;
  std::istringstream lines(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(lines, raw)) {
    ++line_no;
    const std::string line = Trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    std::istringstream words(line);
    ScriptCommand c;
    c.line = line_no;
    words >> c.name;
    const auto it = Commands().find(c.name);
    if (it == Commands().end()) return Error{where + "unknown command '" + c.name + "'"};
    const Syntax& syntax = it->second;
    if (syntax.min_words == -1) {
      // The rest of the line, so that names and paths may hold spaces.
      const std::string rest = Trim(line.substr(c.name.size()));
      if (rest.empty()) return Error{where + c.name + " needs an argument"};
      c.args.push_back(rest);
      commands.push_back(std::move(c));
      continue;
    }
    std::vector<std::string> all;
    for (std::string w; words >> w;) all.push_back(w);
    // Numbers fill the numeric slots in order; words (a button name) may sit among them.
    for (const std::string& word : all) {
      double v = 0;
      if (static_cast<int>(c.numbers.size()) < syntax.max_numbers && ParseNumber(word, &v)) {
        c.numbers.push_back(v);
      } else {
        c.args.push_back(word);
      }
    }
    const int n = static_cast<int>(c.numbers.size()), w = static_cast<int>(c.args.size());
    if (n < syntax.min_numbers || w < syntax.min_words || w > syntax.max_words)
      return Error{where + "'" + line + "': wrong arguments for " + c.name +
                   " (see docs/workstation.md, \"Scripts\")"};
    if ((c.name == "click" || c.name == "drag") && w == 1 && !IsButton(c.args[0]))
      return Error{where + "button '" + c.args[0] + "' is not left, right or middle"};
    if (c.name == "mode" && c.args[0] != "inspect" && c.args[0] != "measure" && c.args[0] != "register")
      return Error{where + "mode '" + c.args[0] + "' is not inspect, measure or register"};
    if (c.name == "toggle" && c.args[1] != "on" && c.args[1] != "off")
      return Error{where + "toggle " + c.args[0] + " '" + c.args[1] + "': expected on or off"};
    if (c.name == "wait_frames" && c.numbers[0] < 0)
      return Error{where + "wait_frames needs a count >= 0"};
    if (const std::string why = CheckRegionFlyCommand(c); !why.empty()) return Error{where + why};
    if (const std::string why = CheckProjectCommand(c); !why.empty()) return Error{where + why};
    commands.push_back(std::move(c));
  }
  return commands;
}

Result<std::vector<ScriptCommand>> LoadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot read the script"};
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScript(text.str(), path);
}

}  // namespace plumbline::app
