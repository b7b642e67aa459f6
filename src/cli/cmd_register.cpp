// plumbline register: align a site's SLAM map to its CAD model from four clicks, and save the
// aligned spatial database as a project.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/synth/site.hpp"

namespace plumbline::cli {
namespace {

using nlohmann::json;

json ErrorsJson(const RegistrationErrors& e) {
  return {{"rotation_error_deg", e.rotation_error_deg},
          {"center_error_m", e.center_error_m},
          {"scale_error_rel", e.scale_error_rel}};
}

}  // namespace

int RunRegister(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--out", "--clicks", "--method"}, {"--help"}, &args); !e.empty())
    return Fail("register", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout << "usage: plumbline register SITE_DIR --out PROJECT [--clicks FILE] [--method paper|refined]\n"
                 "  four CAD<->keyframe clicks (default: the site's ground_truth.json clicks) align the\n"
                 "  SLAM map to the CAD model; the aligned database is saved to PROJECT (SQLite).\n";
    return args.Has("--help") ? 0 : 1;
  }
  const auto out = args.Get("--out");
  if (!out) return Fail("register", "--out PROJECT is required");
  RegistrationOptions options;
  options.method = args.Get("--method").value_or("refined");
  if (options.method != "paper" && options.method != "refined")
    return Fail("register", "--method must be paper or refined");

  auto site = LoadSite(args.positional[0]);
  if (!site) return Fail("register", site.error().message);
  std::filesystem::path clicks_file = args.Get("--clicks").value_or("");
  if (clicks_file.empty()) {
    if (!site->has_ground_truth)
      return Fail("register", "no --clicks FILE given and the site has no ground_truth.json clicks");
    clicks_file = site->ground_truth;
  }
  auto clicks = ReadClicksJson(clicks_file);
  if (!clicks) return Fail("register", clicks.error().message);
  auto cad = LoadCadModel(site->cad_model);
  if (!cad) return Fail("register", cad.error().message);
  auto map = ReadSlamMap(site->map_colmap);
  if (!map) return Fail("register", map.error().message);
  const RayCaster scene(*cad);

  RegistrationInput input;
  input.map = &*map;
  input.cad = &scene;
  input.images_dir = site->images_dir;
  input.clicks = *clicks;
  options.compute_both = site->has_ground_truth;
  const RegistrationReport report = RegisterMap(input, options);
  if (!report.success) return Fail("register", report.message);

  json j = json::parse(RegistrationReportJson(report));
  if (site->has_ground_truth) {
    std::vector<Rigid3d> truth;
    for (const auto& kf : site->keyframes) truth.push_back(kf.cam_from_cad);
    j["ground_truth"]["paper"] = ErrorsJson(CompareWithTruth(report.cad_from_map_paper, site->cad_from_map, *map, truth));
    if (report.refine.success)
      j["ground_truth"]["refined"] =
          ErrorsJson(CompareWithTruth(report.refine.cad_from_map, site->cad_from_map, *map, truth));
  }

  ProjectData project = MakeRegisteredProject(
      std::move(*map), {report.method, report.cad_from_map, j.dump()}, std::filesystem::absolute(site->dir).string(),
      std::filesystem::absolute(site->cad_model).string(), std::filesystem::absolute(site->images_dir).string());
  if (auto s = SaveProject(project, *out); !s) return Fail("register", s.error().message);
  j["project"] = *out;
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
