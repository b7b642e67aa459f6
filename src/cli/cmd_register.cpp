// plumbline register: align a SLAM map to its CAD model from four clicks. Either a site folder
// (its map and model; saved as a new project with --out) or a project made by `plumbline new`
// (registered in place, in one transaction: a failed registration leaves the file as it was).
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "check_keyframes.hpp"
#include "commands.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/eval/registration_truth.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/registration/horn.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ErrorsJson(const RegistrationErrors& e) {
  return {{"rotation_error_deg", e.rotation_error_deg},
          {"center_error_m", e.center_error_m},
          {"scale_error_rel", e.scale_error_rel}};
}

int RegisterProjectInPlace(const std::string& file, const Args& args,
                           const RegisterProjectOptions& options) {
  const auto clicks_file = args.Get("--clicks");
  if (!clicks_file)
    return Fail("register", "registering a project needs --clicks FILE (docs/registration.md)");
  if (args.Get("--out")) return Fail("register", "a project is registered in place: drop --out");
  auto project = LoadProject(file);
  if (!project) return Fail("register", project.error().message);
  if (Status chosen = SelectFlight(*project, args.Get("--flight").value_or("")); !chosen)
    return Fail("register", file + ": " + chosen.error().message);
  if (auto date = args.Get("--date")) {
    if (!project->date.empty() && project->date != *date)
      return Fail("register", file + ": flight " + std::to_string(project->flight_id) +
                                  " was flown on " + project->date + ", not " + *date);
    if (!IsFlightDate(*date)) return Fail("register", "--date '" + *date + "' is not YYYY-MM-DD");
    project->date = *date;
  }
  auto clicks = ReadClicksJson(*clicks_file);
  if (!clicks) return Fail("register", clicks.error().message);
  if (auto id = ResolveClickedKeyframe(*clicks, project->map); !id)
    return Fail("register", *clicks_file + ": " + id.error().message);
  const std::vector<MissingInput> missing = MissingInputs(*project, file);
  if (!missing.empty())
    return Fail("register", file + ": input not found: " + missing.front().Describe() +
                                " (point the project to it: plumbline relink " + file +
                                " --model FILE --images DIR)");
  const fs::path model = ResolveInputPath(project->cad_model, file);
  auto cad = LoadCadModel(model);
  if (!cad) return Fail("register", cad.error().message);
  const RayCaster scene(*cad);
  const std::size_t old_planes = project->planes.size();
  const RegisterProjectReport r = RegisterProject(
      *project, *cad, scene, *clicks, ResolveInputPath(project->images_dir, file), options);
  if (!r.success()) return Fail("register", r.registration.message);
  json j = json::parse(RegistrationReportJson(r.registration));
  if (r.checked) j["keyframe_check"] = CheckSummaryJson(*project, r.check);
  // Back into the file it came from: refused if another program saved it meanwhile.
  if (auto s = SaveProject(
          *project, file, {.expected_revision = project->revision, .writer = "plumbline register"});
      !s)
    return Fail("register", s.error().message);
  j["project"] = file;
  if (old_planes)
    j["notes"].push_back(std::to_string(old_planes) +
                         " planes of the previous registration cleared: run plumbline planes");
  if (!project->measurements.empty())
    j["notes"].push_back(
        std::to_string(project->measurements.size()) +
        " measurements kept with their previous distances: open the project to measure them again");
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

int RunRegister(int argc, char** argv) {
  Args args;
  if (auto e =
          ParseArgs(argc, argv, 2, {"--out", "--clicks", "--method", "--map", "--date", "--flight"},
                    {"--help", "--no-check", "--sideways"}, &args);
      !e.empty())
    return Fail("register", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout
        << "usage: plumbline register PROJECT --clicks FILE [--method paper|refined] [--no-check]\n"
           "       plumbline register SITE_DIR --out PROJECT [--clicks FILE] [--map PATH] "
           "[--method paper|refined]\n"
           "                          [--no-check] [--date YYYY-MM-DD]\n"
           "  four CAD<->keyframe clicks align the SLAM map to the CAD model. A project made by\n"
           "  plumbline new is registered in place; a site folder (default clicks: its\n"
           "  ground_truth.json; --map: another map of the same images, e.g. COLMAP's) is saved to "
           "PROJECT.\n"
           "  Then every keyframe is checked against the model; those that disagree are excluded\n"
           "  from queries, inspection and texturing (--no-check: skip).\n"
           "  --sideways: the clicked image may be turned a quarter (a portrait photo whose\n"
           "  rotation was never applied); by default its up must be the model's up.\n"
           "  --date: the day the site was flown (the project's first flight; later flights:\n"
           "  plumbline add-flight). --flight DATE|N: the flight of PROJECT to register again.\n";
    return args.Has("--help") ? 0 : 1;
  }
  RegisterProjectOptions options;
  options.registration.method = args.Get("--method").value_or("refined");
  options.check_keyframes = !args.Has("--no-check");
  // A quarter-turned CAD order fits square windows' clicks exactly; only the image's roll tells
  // it from the truth (docs/registration.md, "Faulty clicks").
  if (args.Has("--sideways")) options.registration.max_image_up_angle_deg = 120;
  options.check = CheckOptionsWithProgress();
  if (auto s = options.Check(); !s) return Fail("register", s.error().message);
  const std::string target = args.positional[0];
  std::error_code ec;
  if (fs::is_regular_file(target, ec)) return RegisterProjectInPlace(target, args, options);

  const auto out = args.Get("--out");
  if (!out) return Fail("register", "--out PROJECT is required");
  if (auto date = args.Get("--date"); date && !IsFlightDate(*date))
    return Fail("register", "--date '" + *date + "' is not YYYY-MM-DD");
  if (args.Get("--flight")) return Fail("register", "--flight is for a project: drop it");
  // A new project from a site replaces --out; a project of several flights there would lose them.
  if (fs::exists(*out, ec)) {
    if (auto existing = LoadProject(*out); existing && !existing->other_flights.empty())
      return Fail("register", *out + " holds " +
                                  std::to_string(existing->other_flights.size() + 1) +
                                  " flights, which registering a site into it would replace; " +
                                  "give another --out, or plumbline add-flight to add this one");
  }
  auto site = LoadSite(target);
  if (!site) return Fail("register", site.error().message);
  std::filesystem::path clicks_file = args.Get("--clicks").value_or("");
  if (clicks_file.empty()) {
    if (!site->has_ground_truth)
      return Fail("register",
                  "no --clicks FILE given and the site has no ground_truth.json clicks");
    clicks_file = site->ground_truth;
  }
  auto clicks = ReadClicksJson(clicks_file);
  if (!clicks) return Fail("register", clicks.error().message);
  auto cad = LoadCadModel(site->cad_model);
  if (!cad) return Fail("register", cad.error().message);
  const fs::path map_path = args.Get("--map").value_or(site->map_colmap.string());
  auto map_input = ReadMapInput(map_path);
  if (!map_input) return Fail("register", map_input.error().message);
  SlamMap& map = map_input->map;
  // Clicks from the site's truth name the simulator's keyframe id; another map numbers its
  // keyframes its own way, so they are matched by image name.
  if (args.Get("--map") && args.Get("--clicks").value_or("").empty() && clicks->image.empty())
    for (const SiteKeyframeTruth& t : site->keyframes)
      if (t.id == clicks->keyframe) clicks->image = fs::path(t.image).filename().string();
  if (auto s = CheckImagesAgainstMap(map, site->images_dir); !s)
    return Fail("register", s.error().message);
  const RayCaster scene(*cad);

  ProjectData project;
  project.site_dir = PortableInputPath(site->dir, *out);
  project.cad_model = PortableInputPath(site->cad_model, *out);
  project.images_dir = PortableInputPath(site->images_dir, *out);
  project.map = std::move(map);
  project.map_source = PortableInputPath(map_input->source, *out);
  project.cad_fingerprint = CadFingerprint(*cad);
  project.date = args.Get("--date").value_or("");
  options.registration.compute_both = site->has_ground_truth;
  const RegisterProjectReport registered =
      RegisterProject(project, *cad, scene, *clicks, site->images_dir, options);
  const RegistrationReport& report = registered.registration;
  if (!report.success) return Fail("register", report.message);
  json j = json::parse(RegistrationReportJson(report));
  if (registered.checked) j["keyframe_check"] = CheckSummaryJson(project, registered.check);
  const SlamMap& registered_map = project.map;
  if (site->has_ground_truth) {
    bool all_found = false;
    const std::vector<Rigid3d> truth = TrueCamFromCadByImage(*site, registered_map, &all_found);
    if (all_found) {
      // The truth knows the simulator's map frame only: another map is judged by its keyframes.
      const bool own_map = !args.Get("--map");
      auto errors = [&](const Sim3d& est) {
        return ErrorsJson(own_map ? CompareWithTruth(est, site->cad_from_map, registered_map, truth)
                                  : CompareKeyframesWithTruth(est, registered_map, truth));
      };
      // The best any registration could do with this map: the similarity that puts its camera
      // centres on the true ones (Horn), and what is left; it separates the map's own error from
      // the registration's.
      std::vector<Eigen::Vector3d> in_map, in_cad;
      for (std::size_t k = 0; k < registered_map.keyframes.size(); ++k) {
        in_map.push_back(registered_map.keyframes[k].cam_from_world.Center());
        in_cad.push_back(truth[k].Center());
      }
      if (const auto oracle = EstimateSimilarityHorn(in_map, in_cad)) {
        double sum = 0;
        for (std::size_t k = 0; k < in_map.size(); ++k)
          sum += (*oracle * in_map[k] - in_cad[k]).squaredNorm();
        j["ground_truth"]["map_best_fit"] = errors(*oracle);
        j["ground_truth"]["map_best_fit"]["center_rms_m"] = std::sqrt(sum / in_map.size());
      }
      j["ground_truth"]["paper"] = errors(report.cad_from_map_paper);
      if (report.refine.success) j["ground_truth"]["refined"] = errors(report.refine.cad_from_map);
    }
  }
  // The project keeps the report as printed (with the truth's errors, for a synthetic site).
  project.registration.report_json = j.dump();

  // Against the truth, the keyframes the check kept, at the poses the project now holds
  // (relocalised ones included): what queries, inspection and texturing use.
  if (site->has_ground_truth && !project.keyframe_checks.empty()) {
    bool all_found = false;
    const std::vector<Rigid3d> truth = TrueCamFromCadByImage(*site, project.map, &all_found);
    double angle = 0, centre = 0;
    int kept = 0;
    std::vector<Eigen::Vector3d> kept_in_map, kept_true;
    std::vector<std::size_t> kept_index;
    for (std::size_t k = 0; all_found && k < project.map.keyframes.size(); ++k) {
      if (project.keyframe_checks[k].state == "excluded") continue;
      angle += RotationAngleDeg(project.keyframe_cam_from_cad[k].rotation, truth[k].rotation);
      centre += (project.keyframe_cam_from_cad[k].Center() - truth[k].Center()).norm();
      ++kept;
      if (project.keyframe_checks[k].state != "relocalised") {
        kept_in_map.push_back(project.map.keyframes[k].cam_from_world.Center());
        kept_true.push_back(truth[k].Center());
        kept_index.push_back(k);
      }
    }
    if (kept > 0)
      j["ground_truth"]["kept_keyframes"] = {{"keyframes", kept},
                                             {"rotation_error_deg", angle / kept},
                                             {"center_error_m", centre / kept}};
    // The best any registration could do with the kept part of the map (a similarity on its
    // centres): separates a bent map from a misregistered one.
    if (const auto fit = kept_in_map.size() >= 3 ? EstimateSimilarityHorn(kept_in_map, kept_true)
                                                 : std::nullopt) {
      double sum = 0;
      for (std::size_t i = 0; i < kept_in_map.size(); ++i)
        sum += (*fit * kept_in_map[i] - kept_true[i]).squaredNorm();
      j["ground_truth"]["kept_keyframes"]["map_best_fit_center_rms_m"] =
          std::sqrt(sum / kept_in_map.size());
      double rotation = 0;
      for (std::size_t k : kept_index)
        rotation +=
            RotationAngleDeg(TransformPose(project.map.keyframes[k].cam_from_world, *fit).rotation,
                             truth[k].rotation);
      j["ground_truth"]["kept_keyframes"]["map_best_fit_rotation_deg"] =
          rotation / kept_index.size();
    }
  }
  if (auto s = SaveProject(project, *out, {.writer = "plumbline register"}); !s)
    return Fail("register", s.error().message);
  j["project"] = *out;
  for (const std::string& note : map_input->notes) j["notes"].push_back(note);
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
