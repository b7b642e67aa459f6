// plumbline planes: fit planes to a registered project's aligned map (paper section 5.3) and keep
// them, with each point's assignment, in the project.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/spatial/project_planes.hpp"

namespace plumbline::cli {

int RunPlanes(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--threshold", "--min-inliers", "--threads", "--flight"},
                         {"--help", "--dry-run"}, &args);
      !e.empty())
    return Fail("planes", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout << "usage: plumbline planes PROJECT [--threshold M] [--min-inliers N] [--threads N] "
                 "[--dry-run] [--flight DATE|N]\n"
                 "  fits planes to the registered map (CAD frame) and saves them in PROJECT\n";
    return args.Has("--help") ? 0 : 1;
  }
  const std::string file = args.positional[0];
  auto project = LoadProject(file);
  if (!project) return Fail("planes", project.error().message);
  if (Status chosen = SelectFlight(*project, args.Get("--flight").value_or("")); !chosen)
    return Fail("planes", file + ": " + chosen.error().message);
  if (!project->registered)
    return Fail("planes", file + ": not registered yet (run plumbline register)");
  if (project->point_in_cad.empty()) return Fail("planes", file + ": the map has no points");
  PlaneFitOptions options;
  long n = 0;
  if (auto t = args.Get("--threshold"))
    if (!ParseDouble(*t, &options.distance_threshold_m) || !(options.distance_threshold_m > 0) ||
        options.distance_threshold_m > 10)
      return Fail("planes", "--threshold must be a distance in metres, > 0 and <= 10");
  if (auto m = args.Get("--min-inliers")) {
    if (!ParseInt(*m, &n) || n < 3 || n > 100000000)
      return Fail("planes", "--min-inliers must be a number >= 3");
    options.min_inliers = static_cast<int>(n);
  }
  if (auto t = args.Get("--threads")) {
    if (!ParseInt(*t, &n) || n < 0 || n > 256)
      return Fail("planes", "--threads must be 0 (all) .. 256");
    options.threads = static_cast<int>(n);
  }

  const PlaneFitReport fit = FitProjectPlanes(&*project, options);
  nlohmann::json planes = nlohmann::json::array();
  for (const Plane& p : fit.planes)
    planes.push_back(
        {{"normal", {p.normal.x(), p.normal.y(), p.normal.z()}},
         {"offset", p.offset},
         {"inliers", p.inliers.size()},
         {"rms_m", p.rms_m},
         {"bounds_min", {p.bounds.min().x(), p.bounds.min().y(), p.bounds.min().z()}},
         {"bounds_max", {p.bounds.max().x(), p.bounds.max().y(), p.bounds.max().z()}}});
  if (!args.Has("--dry-run")) {
    // Another writer (the window saving measurements) may have saved while the planes were
    // fitted: its work is kept and the planes go onto its version, when it has the same map.
    const ProjectData& fitted = *project;
    const ProjectChange put_planes = [&fitted](ProjectData& on_disk) -> Status {
      if (!SameAlignedMap(on_disk, fitted))
        return Error{
            "its map or registration is not the one the planes were fitted to: run "
            "plumbline planes again"};
      on_disk.planes = fitted.planes;
      on_disk.point_plane = fitted.point_plane;
      return Ok{};
    };
    ProjectSaveReport saved;
    if (auto s =
            SaveProjectMerging(*project, file, put_planes, {.writer = "plumbline planes"}, &saved);
        !s)
      return Fail("planes", s.error().message);
    if (saved.merges > 0)
      std::cerr << "plumbline planes: " << file
                << " was saved by another program while the planes were fitted: the planes were "
                   "added to its version\n";
  }
  std::cout << nlohmann::json{{"project", file},        {"points", project->point_in_cad.size()},
                              {"planes", planes},       {"outliers", fit.outliers},
                              {"seconds", fit.seconds}, {"saved", !args.Has("--dry-run")}}
                   .dump(2)
            << "\n";
  return 0;
}

}  // namespace plumbline::cli
