#include "shader_dir.hpp"

#include <unistd.h>

#include <cstdlib>
#include <system_error>
#include <vector>

namespace plumbline::app {

std::filesystem::path FindShaderDir(std::string* tried) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("PLUMBLINE_SHADER_DIR"); env && *env)
    candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / "shaders");
  candidates.emplace_back(PLUMBLINE_SOURCE_SHADER_DIR);
  tried->clear();
  for (const fs::path& dir : candidates) {
    if (fs::exists(dir / "mesh.vert", ec)) return dir;
    *tried += (tried->empty() ? "" : ", ") + dir.string();
  }
  return {};
}

}  // namespace plumbline::app
