#include "script.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "script_commands.hpp"
#include "script_input.hpp"
#include "script_inspect.hpp"
#include "script_project.hpp"
#include "script_region_fly.hpp"
#include "script_session.hpp"
#include "script_view.hpp"
#include "script_wizard.hpp"

namespace plumbline::app {
namespace {

struct CommandSyntax {
  ScriptArgs args;
  ScriptCheckFn check = nullptr;
};

const std::map<std::string, CommandSyntax>& Commands() {
  static const std::map<std::string, CommandSyntax> kCommands = [] {
    std::map<std::string, CommandSyntax> commands;
#define PLUMBLINE_SCRIPT_SYNTAX(command_name, arguments, check, run)                      \
  PLUMBLINE_CHECK(commands.emplace(command_name, CommandSyntax{arguments, check}).second, \
                  "script command '" command_name "' is declared twice");
    PLUMBLINE_SCRIPT_COMMANDS(PLUMBLINE_SCRIPT_SYNTAX)
#undef PLUMBLINE_SCRIPT_SYNTAX
    return commands;
  }();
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

// The arguments of `line` into c (its name already read from `words`, the rest of the line);
// empty, or why they are wrong.
std::string ReadArguments(const std::string& line, std::istringstream& words,
                          const ScriptArgs& syntax, ScriptCommand* c) {
  if (syntax.min_words == -1) {
    // The rest of the line, so that names and paths may hold spaces.
    const std::string rest = Trim(line.substr(c->name.size()));
    if (rest.empty()) return c->name + " needs an argument";
    c->args.push_back(rest);
    return {};
  }
  // Numbers fill the numeric slots in order; words (a button name) may sit among them.
  for (std::string word; words >> word;) {
    double v = 0;
    if (static_cast<int>(c->numbers.size()) < syntax.max_numbers && ParseNumber(word, &v)) {
      c->numbers.push_back(v);
    } else {
      c->args.push_back(word);
    }
  }
  const int n = static_cast<int>(c->numbers.size()), w = static_cast<int>(c->args.size());
  if (n < syntax.min_numbers || w < syntax.min_words || w > syntax.max_words)
    return "'" + line + "': wrong arguments for " + c->name +
           " (see docs/workstation.md, \"Scripts\")";
  return {};
}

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
    ScriptCommand c;
    c.line = line_no;
    std::istringstream words(line);
    words >> c.name;
    const auto it = Commands().find(c.name);
    if (it == Commands().end()) return Error{where + "unknown command '" + c.name + "'"};
    const CommandSyntax& syntax = it->second;
    std::string why = ReadArguments(line, words, syntax.args, &c);
    if (why.empty() && syntax.check) why = syntax.check(c);
    if (!why.empty()) return Error{where + why};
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
