// The projects the engineer opened or created last (issue 12, File > New project's list), kept in
// $XDG_CONFIG_HOME/plumbline/recent.json (else ~/.config/plumbline/recent.json) as
//   {"format": "plumbline-recent", "projects": ["/abs/a.plumbline", ...]}   newest first.
// A missing or broken file is an empty list, never an error: the list is a convenience.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

inline constexpr int kMaxRecentProjects = 8;

struct RecentProject {
  std::string path;     // absolute
  bool exists = false;  // when the list was last read or changed; shown greyed "(missing)" if not
};

// The file from the environment ($XDG_CONFIG_HOME, else $HOME/.config); empty when neither is set
// (then nothing is remembered).
std::filesystem::path RecentProjectsFile();

// The list in `file`, newest first, at most kMaxRecentProjects; empty when the file is missing,
// unreadable or not the format above.
std::vector<RecentProject> LoadRecentProjects(const std::filesystem::path& file);

// `path` (made absolute) to the front, an older entry of it removed, the list cut to
// kMaxRecentProjects; `exists` refreshed for every entry.
void AddRecentProject(std::vector<RecentProject>& list, const std::filesystem::path& path);

// Writes the list atomically, creating the folder; the error names the file.
Status SaveRecentProjects(const std::vector<RecentProject>& list,
                          const std::filesystem::path& file);

}  // namespace plumbline::app
