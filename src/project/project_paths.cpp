#include "plumbline/project/project_paths.hpp"

#include "plumbline/project/project.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

fs::path Normal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

}  // namespace

std::string PortableInputPath(const fs::path& input, const fs::path& project_file) {
  if (input.empty()) return {};
  const fs::path to = Normal(input);
  const fs::path base = Normal(project_file).parent_path();
  // The first components after the root must agree: /tmp/a and /work/b share only "/", and a
  // relative path between them breaks as soon as either moves.
  auto t = to.begin(), b = base.begin();
  int shared = 0;
  for (; t != to.end() && b != base.end() && *t == *b; ++t, ++b) ++shared;
  const int root_components = to.has_root_directory() ? (to.has_root_name() ? 2 : 1) : 0;
  if (shared <= root_components) return to.string();
  const fs::path rel = to.lexically_relative(base);
  return rel.empty() ? to.string() : rel.string();
}

fs::path ResolveInputPath(const std::string& stored, const fs::path& project_file) {
  if (stored.empty()) return {};
  const fs::path p(stored);
  if (p.is_absolute()) return p.lexically_normal();
  return (Normal(project_file).parent_path() / p).lexically_normal();
}

void RebaseInputPaths(ProjectData& project, const fs::path& from_file, const fs::path& to_file) {
  for (std::string* stored : {&project.site_dir, &project.cad_model})
    *stored = PortableInputPath(ResolveInputPath(*stored, from_file), to_file);
  // Every flight's inputs, the chosen one's and the others'.
  auto rebase_flight = [&](ProjectFlight& flight) {
    for (std::string* stored : {&flight.images_dir, &flight.map_source})
      *stored = PortableInputPath(ResolveInputPath(*stored, from_file), to_file);
  };
  rebase_flight(project);
  for (ProjectFlight& flight : project.other_flights) rebase_flight(flight);
}

}  // namespace plumbline
