#include "recent_projects.hpp"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "plumbline/util/files.hpp"

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

}  // namespace

fs::path RecentProjectsFile() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return fs::path(xdg) / "plumbline" / "recent.json";
  const char* home = std::getenv("HOME");
  if (home && *home) return fs::path(home) / ".config" / "plumbline" / "recent.json";
  return {};
}

std::vector<RecentProject> LoadRecentProjects(const fs::path& file) {
  std::vector<RecentProject> out;
  if (file.empty()) return out;
  Result<std::string> text = ReadFileBytes(file);
  if (!text.ok()) return out;
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "plumbline-recent") return out;
  const nlohmann::json projects = j.value("projects", nlohmann::json::array());
  if (!projects.is_array()) return out;
  for (const nlohmann::json& p : projects) {
    if (!p.is_string() || p.get<std::string>().empty()) continue;
    const std::string path = p.get<std::string>();
    if (std::any_of(out.begin(), out.end(), [&](const RecentProject& r) { return r.path == path; }))
      continue;
    out.push_back({path, Exists(path)});
    if (static_cast<int>(out.size()) == kMaxRecentProjects) break;
  }
  return out;
}

void AddRecentProject(std::vector<RecentProject>& list, const fs::path& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  const std::string p = (ec ? path : absolute).lexically_normal().string();
  list.erase(
      std::remove_if(list.begin(), list.end(), [&](const RecentProject& r) { return r.path == p; }),
      list.end());
  list.insert(list.begin(), {p, true});
  if (static_cast<int>(list.size()) > kMaxRecentProjects) list.resize(kMaxRecentProjects);
  for (RecentProject& r : list) r.exists = Exists(r.path);
}

Status SaveRecentProjects(const std::vector<RecentProject>& list, const fs::path& file) {
  if (file.empty()) return Ok{};
  nlohmann::json projects = nlohmann::json::array();
  for (const RecentProject& r : list) projects.push_back(r.path);
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) return Error{file.parent_path().string() + ": cannot create the folder: " + ec.message()};
  return WriteFileAtomic(
      file, nlohmann::json{{"format", "plumbline-recent"}, {"projects", projects}}.dump(2) + "\n");
}

}  // namespace plumbline::app
