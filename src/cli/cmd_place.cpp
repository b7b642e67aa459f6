// plumbline place: keyframes the check excluded, placed by clicks of their own (issue 12). After
// `register`, a group the model could not place (a glued facade of a repeated building, a split
// reconstruction's other part) is registered on its own from four clicks in one of its images;
// the project is saved once, after every --clicks given has placed its group.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/keyframe_place.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline::cli {

namespace fs = std::filesystem;
using nlohmann::json;

int RunPlace(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--clicks", "--truth", "--flight"}, {"--help"}, &args);
      !e.empty())
    return Fail("place", e);
  const std::vector<std::string> clicks_files = args.GetAll("--clicks");
  if (args.Has("--help") || args.positional.size() != 1 || clicks_files.empty()) {
    std::cout
        << "usage: plumbline place PROJECT --clicks FILE [--clicks FILE ...] [--truth SITE_DIR]\n"
           "                       [--flight DATE|N]\n"
           "  places keyframes that the check after `register` excluded, by clicks of their own: "
           "four\n"
           "  CAD<->pixel corners in one excluded keyframe (the clicks file of docs/inputs.md) "
           "register\n"
           "  its group (the excluded keyframes sharing map points with it) on its own, and the "
           "group is\n"
           "  checked against the model again. --truth: errors of the placed keyframes (synthetic "
           "site).\n";
    return args.Has("--help") ? 0 : 1;
  }
  const std::string file = args.positional[0];
  auto project = LoadProject(file);
  if (!project) return Fail("place", project.error().message);
  if (Status chosen = SelectFlight(*project, args.Get("--flight").value_or("")); !chosen)
    return Fail("place", file + ": " + chosen.error().message);
  const std::vector<MissingInput> missing = MissingInputs(*project, file);
  if (!missing.empty())
    return Fail("place", file + ": input not found: " + missing.front().Describe() +
                             " (plumbline relink " + file + ")");
  std::optional<Site> site;
  if (auto t = args.Get("--truth")) {
    auto s = LoadSite(*t);
    if (!s) return Fail("place", s.error().message);
    if (!s->has_ground_truth) return Fail("place", *t + ": the site has no ground_truth.json");
    site = std::move(*s);
  }
  auto cad = LoadCadModel(ResolveInputPath(project->cad_model, file));
  if (!cad) return Fail("place", cad.error().message);
  const RayCaster scene(*cad);
  ProjectData resolved = std::move(*project);
  const std::string stored_images = resolved.images_dir;
  resolved.images_dir = ResolveInputPath(stored_images, file).string();

  json out = {{"project", file}, {"placed", json::array()}};
  for (const std::string& clicks_file : clicks_files) {
    auto clicks = ReadClicksJson(clicks_file);
    if (!clicks) return Fail("place", clicks.error().message);
    std::fprintf(stderr, "plumbline: placing the group of the keyframe clicked in %s\n",
                 clicks_file.c_str());
    const PlaceReport r = PlaceByClicks(resolved, *cad, scene, *clicks);
    if (!r.success) return Fail("place", clicks_file + ": " + r.message + " (nothing saved)");
    json j = {{"clicks", clicks_file},
              {"keyframes", r.keyframes},
              {"points_moved", r.points_moved},
              {"registration", json::parse(RegistrationReportJson(r.registration))}};
    j["registration"].erase("timings_ms");
    if (site) {
      bool all_found = false;
      const std::vector<Rigid3d> truth = TrueCamFromCadByImage(*site, resolved.map, &all_found);
      double angle = 0, centre = 0, worst = 0;
      for (std::size_t k = 0; all_found && k < resolved.map.keyframes.size(); ++k) {
        if (std::find(r.keyframes.begin(), r.keyframes.end(), resolved.map.keyframes[k].id) ==
            r.keyframes.end())
          continue;
        angle += RotationAngleDeg(resolved.keyframe_cam_from_cad[k].rotation, truth[k].rotation);
        const double e = (resolved.keyframe_cam_from_cad[k].Center() - truth[k].Center()).norm();
        centre += e;
        worst = std::max(worst, e);
      }
      if (all_found)
        j["ground_truth"] = {{"rotation_error_deg", angle / r.keyframes.size()},
                             {"center_error_m", centre / r.keyframes.size()},
                             {"max_center_error_m", worst}};
    }
    out["placed"].push_back(j);
    out["keyframe_check"] = r.counts;
  }
  resolved.images_dir = stored_images;
  if (auto s = SaveProject(resolved, file,
                           {.expected_revision = resolved.revision, .writer = "plumbline place"});
      !s)
    return Fail("place", s.error().message);
  if (!resolved.planes.empty())
    out["notes"].push_back(
        "the planes were fitted before these keyframes' points moved: run plumbline planes again");
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
