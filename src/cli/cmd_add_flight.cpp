// plumbline add-flight: a later flight over the same building added to a project (issue 17). Its
// images and map are checked as `plumbline new` checks them, it is registered to the model, and
// the project is saved with it in one transaction; any failure leaves the project as it was.
#include <iostream>

#include <nlohmann/json.hpp>

#include "check_keyframes.hpp"
#include "commands.hpp"
#include "mapping.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/eval/registration_truth.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/flight_registration.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline::cli {

nlohmann::json ColmapReportJson(const ColmapReport& r);  // cmd_map.cpp

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void Usage() {
  std::cout
      << "usage: plumbline add-flight PROJECT --images DIR (--map PATH | --mapper colmap)\n"
         "                            --date YYYY-MM-DD [--clicks FILE] [--no-check]\n"
         "                            [--truth SITE_DIR] [--min-share F]\n"
         "                            [--matcher sequential|exhaustive] ...\n"
         "  adds a later flight over the same building: its images, their map (as plumbline\n"
         "  new takes them) and the day it was flown. It is registered to the model through the\n"
         "  flights already registered (features matched between their keyframes, no clicks),\n"
         "  or from four clicks with --clicks, as plumbline register does. Then every keyframe\n"
         "  is checked against the model (--no-check: skip). --truth: the errors against a\n"
         "  synthetic flight's ground truth. --min-share: the share of matched point pairs that\n"
         "  must agree (default 0.2; docs/flights.md). Queries, inspections and textures take\n"
         "  --flight DATE|N; the latest flight by default.\n";
}

// The map of the flight: --map as given, or COLMAP run into "<project>.<date>.colmap" beside the
// project (reused when there).
Result<fs::path> FlightMap(const Args& args, const fs::path& project_file, const std::string& date,
                           json& out) {
  if (auto map = args.Get("--map")) return fs::path(*map);
  ColmapOptions colmap;
  VideoFramesOptions video;
  if (auto e = ParseMappingOptions(args, &colmap, &video); !e.empty()) return Error{e};
  const fs::path map_dir =
      project_file.parent_path() / (project_file.stem().string() + "." + date + ".colmap");
  std::error_code ec;
  if (fs::exists(map_dir / "map.json", ec)) {
    out["notes"].push_back("reused the COLMAP map in " + map_dir.string() +
                           " (delete it to map again)");
    return map_dir;
  }
  if (fs::exists(map_dir, ec))
    return Error{map_dir.string() + ": exists but holds no map.json (remove it)"};
  const ColmapReport r = MapWithProgress(*args.Get("--images"), map_dir, colmap);
  if (!r.success) return Error{r.message};
  out["colmap"] = ColmapReportJson(r);
  return map_dir;
}

// The keyframe check after a registration, trusting `trusted` (map ids); its summary into `j`.
void CheckFlight(const Args& args, const CadModel& cad, ProjectData& flight,
                 const std::vector<std::int64_t>& trusted, json& j) {
  if (args.Has("--no-check")) return;
  KeyframeCheckOptions check = CheckOptionsWithProgress();
  check.trusted_keyframes = trusted;
  // The check reads the keyframe images through images_dir, as given on the command line.
  const std::string stored = std::exchange(flight.images_dir, *args.Get("--images"));
  const ModelCheckReport r = CheckAgainstModel(flight, cad, check);
  flight.images_dir = stored;
  j["keyframe_check"] = CheckSummaryJson(flight, r);
}

Result<json> RegisterByClicks(const Args& args, const CadModel& cad, const RayCaster& scene,
                              ProjectData& flight) {
  const std::string clicks_file = *args.Get("--clicks");
  auto clicks = ReadClicksJson(clicks_file);
  if (!clicks) return clicks.error();
  if (auto id = ResolveClickedKeyframe(*clicks, flight.map); !id)
    return Error{clicks_file + ": " + id.error().message};
  RegisterProjectOptions options;
  options.check_keyframes = !args.Has("--no-check");
  options.check = CheckOptionsWithProgress();
  const RegisterProjectReport r =
      RegisterProject(flight, cad, scene, *clicks, *args.Get("--images"), options);
  if (!r.success()) return Error{r.registration.message};
  json j = json::parse(RegistrationReportJson(r.registration));
  if (r.checked) j["keyframe_check"] = CheckSummaryJson(flight, r.check);
  j["by"] = "clicks";
  return j;
}

json FlightMatchJson(const FlightRegistrationReport& r) {
  json keyframes = json::array();
  for (const FlightKeyframeMatch& k : r.keyframes)
    keyframes.push_back({{"keyframe", k.keyframe_id},
                         {"image", k.image},
                         {"matches", k.matches},
                         {"inliers", k.inliers},
                         {"matched_with", k.matched_with},
                         {"matched_flights", k.matched_flights}});
  return {{"reference_keyframes", r.reference_keyframes},
          {"keyframes_matched", r.keyframes.size()},
          {"keyframes_agreeing", r.keyframes_agreeing},
          {"point_pairs", r.matches},
          {"inliers", r.inliers},
          {"inlier_share", r.inlier_share},
          {"inlier_rms_m", r.inlier_rms_m},
          {"keyframes", keyframes}};
}

Result<json> RegisterThroughFlights(const Args& args, const ProjectData& project,
                                    const fs::path& file, const CadModel& cad,
                                    const RayCaster& scene, ProjectData& flight) {
  FlightRegistrationOptions options;
  if (auto share = args.Get("--min-share")) {
    if (!ParseDouble(*share, &options.min_inlier_share) || !(options.min_inlier_share > 0) ||
        options.min_inlier_share >= 1)
      return Error{"--min-share must be a fraction, > 0 and < 1 (got '" + *share + "')"};
  }
  options.progress = [](const std::string& stage, int done, int total) {
    if (done == total || done % 10 == 0)
      std::fprintf(stderr, "plumbline: %s %d/%d\n", stage.c_str(), done, total);
  };
  const FlightRegistrationReport r =
      RegisterFlightThroughFlights(project, file, flight, *args.Get("--images"), scene, options);
  if (!r.success) return Error{"not registered through the other flights: " + r.message};
  RegistrationRecord& record = flight.registration;
  record.method = "flights";
  record.cad_from_map = r.cad_from_map;
  record.scale_sigma_rel = r.refinement.scale_sigma_rel;
  record.rotation_sigma_deg = r.refinement.rotation_sigma_deg;
  record.translation_sigma_m = r.refinement.translation_sigma_m;
  // The two keyframes with the most agreeing pairs stand where the clicked pair stands.
  std::vector<const FlightKeyframeMatch*> posed;
  for (const FlightKeyframeMatch& k : r.keyframes) posed.push_back(&k);
  std::sort(posed.begin(), posed.end(),
            [](const auto* a, const auto* b) { return a->inliers > b->inliers; });
  record.keyframe0 = posed[0]->keyframe_id;
  record.keyframe1 = posed[1]->keyframe_id;
  ApplyRegistration(flight);
  // The matching can be fooled by a repetitive building: what the flight shows must agree with
  // what the registered flights show of the same walls.
  const FlightCheckReport across =
      CheckFlightAgainstFlights(project, file, flight, *args.Get("--images"), cad);
  if (!across.agrees) return Error{"not registered through the other flights: " + across.message};
  json j = {{"by", "flights"},
            {"method", "flights"},
            {"matching", FlightMatchJson(r)},
            {"cad_from_map",
             {{"scale", r.cad_from_map.scale},
              {"rotation_wxyz",
               {r.cad_from_map.rotation.w(), r.cad_from_map.rotation.x(),
                r.cad_from_map.rotation.y(), r.cad_from_map.rotation.z()}},
              {"translation",
               {r.cad_from_map.translation.x(), r.cad_from_map.translation.y(),
                r.cad_from_map.translation.z()}}}},
            {"refinement",
             {{"points_used", r.refinement.points_used},
              {"inliers", r.refinement.inliers},
              {"median_surface_distance_m", r.refinement.median_surface_distance_m},
              {"rms_inlier_distance_m", r.refinement.rms_inlier_distance_m},
              {"scale_sigma_rel", r.refinement.scale_sigma_rel},
              {"rotation_sigma_deg", r.refinement.rotation_sigma_deg},
              {"translation_sigma_m", r.refinement.translation_sigma_m}}},
            {"against_registered_flights",
             {{"keyframes", across.keyframes},
              {"excluded", across.excluded},
              {"view_pairs", across.pairs_with_registered},
              {"agreeing", across.agreeing},
              {"disagreeing", across.disagreeing}}}};
  CheckFlight(args, cad, flight, {record.keyframe0, record.keyframe1}, j);
  return j;
}

// The registered flight against a synthetic flight's truth (its site folder), by image name.
Result<json> TruthErrors(const std::string& site_dir, const ProjectFlight& flight) {
  auto site = LoadSite(site_dir);
  if (!site) return site.error();
  if (!site->has_ground_truth) return Error{site_dir + ": the site has no ground_truth.json"};
  bool all_found = false;
  const std::vector<Rigid3d> truth = TrueCamFromCadByImage(*site, flight.map, &all_found);
  if (!all_found) return Error{site_dir + ": not every keyframe of the flight is in its truth"};
  const RegistrationErrors e =
      CompareKeyframesWithTruth(flight.registration.cad_from_map, flight.map, truth);
  return json{{"rotation_error_deg", e.rotation_error_deg},
              {"center_error_m", e.center_error_m},
              {"scale_error_rel", e.scale_error_rel}};
}

Status CheckDate(const ProjectData& project, const std::string& date, const fs::path& file) {
  if (!IsFlightDate(date)) return Error{"--date '" + date + "' is not a date YYYY-MM-DD"};
  for (const FlightSummary& f : ListFlights(project))
    if (f.date == date)
      return Error{file.string() + ": already has a flight on " + date + " (flight " +
                   std::to_string(f.flight_id) + "); give another date"};
  return Ok{};
}

// The flight's map (made by COLMAP if asked) and images, checked as a new project's are, against
// the project's model (the same elements as when the project was made).
Result<NewProjectReport> FlightInputs(const Args& args, const ProjectData& project,
                                      const fs::path& file, const std::string& date, json& out) {
  auto map_path = FlightMap(args, file, date, out);
  if (!map_path) return map_path.error();
  InputCheckOptions check;
  check.progress = [](int done, int total) {
    if (done == total || done % 100 == 0)
      std::fprintf(stderr, "plumbline: images checked %d/%d\n", done, total);
  };
  const fs::path model = ResolveInputPath(project.cad_model, file);
  auto made = MakeNewProject({model, *args.Get("--images"), *map_path}, file, check);
  if (!made) return made.error();
  if (!project.cad_fingerprint.empty() && made->project.cad_fingerprint != project.cad_fingerprint)
    return Error{model.string() + ": is not the model the project was made with (" +
                 made->project.cad_fingerprint + ", the project's " + project.cad_fingerprint +
                 "): plumbline relink first"};
  return made;
}

}  // namespace

int RunAddFlight(int argc, char** argv) {
  Args args;
  std::vector<std::string> keys = MappingValueKeys();
  keys.insert(keys.end(),
              {"--images", "--map", "--mapper", "--date", "--clicks", "--truth", "--min-share"});
  std::vector<std::string> flags = MappingFlagKeys();
  flags.insert(flags.end(), {"--help", "--no-check"});
  if (auto e = ParseArgs(argc, argv, 2, keys, flags, &args); !e.empty())
    return Fail("add-flight", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    Usage();
    return args.Has("--help") ? 0 : 1;
  }
  const fs::path file = args.positional[0];
  const auto images = args.Get("--images"), date = args.Get("--date");
  if (!images) return Fail("add-flight", "--images DIR is required (the flight's photos)");
  if (!date) return Fail("add-flight", "--date YYYY-MM-DD is required (the day it was flown)");
  if (args.Get("--map").has_value() == args.Get("--mapper").has_value())
    return Fail("add-flight", "give the map (--map PATH) or a mapper (--mapper colmap), not both");
  if (auto m = args.Get("--mapper"); m && *m != "colmap")
    return Fail("add-flight", "--mapper must be colmap");
  auto project = LoadProject(file);
  if (!project) return Fail("add-flight", project.error().message);
  // The date first: a date given twice should not cost a COLMAP run or a registration.
  if (Status dated = CheckDate(*project, *date, file); !dated)
    return Fail("add-flight", dated.error().message);
  json out;
  auto made = FlightInputs(args, *project, file, *date, out);
  if (!made) return Fail("add-flight", made.error().message);
  const fs::path model = ResolveInputPath(project->cad_model, file);
  auto cad = LoadCadModel(model);
  if (!cad) return Fail("add-flight", cad.error().message);
  const RayCaster scene(*cad);
  ProjectData& flight = made->project;
  auto registered = args.Get("--clicks")
                        ? RegisterByClicks(args, *cad, scene, flight)
                        : RegisterThroughFlights(args, *project, file, *cad, scene, flight);
  if (!registered) return Fail("add-flight", registered.error().message);
  json report = std::move(*registered);
  if (auto truth = args.Get("--truth")) {
    auto errors = TruthErrors(*truth, flight);
    if (!errors) return Fail("add-flight", errors.error().message);
    report["ground_truth"] = *errors;
  }
  flight.registration.report_json = report.dump();
  flight.date = *date;
  if (Status added = AddFlight(*project, std::move(static_cast<ProjectFlight&>(flight))); !added)
    return Fail("add-flight", added.error().message);
  if (auto s =
          SaveProject(*project, file,
                      {.expected_revision = project->revision, .writer = "plumbline add-flight"});
      !s)
    return Fail("add-flight", s.error().message);
  out["project"] = file.string();
  out["flight"] = {{"id", project->flight_id},
                   {"date", project->date},
                   {"keyframes", project->map.keyframes.size()},
                   {"points", project->map.points.size()}};
  out["registration"] = report;
  out["flights"] = ListFlights(*project).size();
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
