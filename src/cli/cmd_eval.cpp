// plumbline eval paper: the paper's experiment (section 6, Tables 1-3, Figure 6) on a site with
// ground truth — register, fit planes, measure each window's four edges by both methods.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "check_keyframes.hpp"
#include "commands.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/eval/paper_experiment.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"

namespace plumbline::cli {
namespace {

using nlohmann::json;

json MethodJson(const MethodStats& m) {
  return {{"mse_cm2", m.mse_cm2},
          {"mean_width_m", m.mean_width_m},
          {"mean_height_m", m.mean_height_m},
          {"std_width_cm", m.std_width_cm},
          {"std_height_cm", m.std_height_cm},
          {"std_combined_cm", m.std_combined_cm}};
}

json TJson(const WelchTest& t) {
  return {{"t", t.t}, {"df", t.df}, {"t_critical", t.t_critical}, {"p_two_tail", t.p_two_tail}};
}

}  // namespace

int RunEval(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--click-noise", "--out", "--windows", "--seed", "--map"},
                         {"--json", "--help", "--snap"}, &args);
      !e.empty())
    return Fail("eval", e);
  if (args.Has("--help") || args.positional.size() != 2 || args.positional[0] != "paper") {
    std::cout << "usage: plumbline eval paper SITE_DIR [--map PATH] [--click-noise PX] [--windows "
                 "N] [--seed S] [--snap] [--json]\n"
                 "                       [--out DIR]\n"
                 "  reproduces the paper's section 6 on a site with ground truth; writes "
                 "figure6.png to DIR;\n"
                 "  --snap: the plane method's clicks are snapped to corners first (the "
                 "magnifier's snap)\n"
                 "  --map: another map of the site's keyframes (e.g. COLMAP's), checked against "
                 "the model\n";
    return args.Has("--help") ? 0 : 1;
  }
  ExperimentOptions options;
  long n = 0;
  if (auto c = args.Get("--click-noise"))
    if (!ParseDouble(*c, &options.click_noise_px))
      return Fail("eval", "--click-noise needs a number of pixels >= 0");
  if (auto w = args.Get("--windows")) {
    if (!ParseInt(*w, &n) || n < 1) return Fail("eval", "--windows needs a number >= 1");
    options.max_windows = static_cast<int>(n);
  }
  if (auto s = args.Get("--seed")) {
    if (!ParseInt(*s, &n) || n < 0) return Fail("eval", "--seed needs a number >= 0");
    options.seed = static_cast<std::uint64_t>(n);
  }
  options.snap_plane_clicks = args.Has("--snap");
  if (auto s = options.Check(); !s) return Fail("eval", s.error().message);
  auto site = LoadSite(args.positional[1]);
  if (!site) return Fail("eval", site.error().message);
  if (!site->has_ground_truth)
    return Fail("eval", site->dir.string() + ": the site has no ground_truth.json");
  // Another map of the same keyframes (--map, e.g. COLMAP's) is read as an engineer's would be;
  // the clicks then name their keyframe by image and the truth is matched by image name.
  const bool own_map = !args.Get("--map");
  auto map_input = ReadMapInput(args.Get("--map").value_or(site->map_colmap.string()));
  if (!map_input) return Fail("eval", map_input.error().message);
  auto cad = LoadCadModel(site->cad_model);
  if (!cad) return Fail("eval", cad.error().message);
  auto clicks = ReadClicksJson(site->ground_truth);
  if (!clicks) return Fail("eval", clicks.error().message);
  if (!own_map)
    for (const SiteKeyframeTruth& t : site->keyframes)
      if (t.id == clicks->keyframe)
        clicks->image = std::filesystem::path(t.image).filename().string();

  // Register (refined) and fit planes, as an engineer would before measuring.
  const RayCaster scene(*cad);
  ProjectData project;
  project.site_dir = site->dir.string();
  project.cad_model = site->cad_model.string();
  project.images_dir = std::filesystem::absolute(site->images_dir).string();
  project.map = std::move(map_input->map);
  RegisterProjectOptions registering;
  registering.check_keyframes = !own_map;  // the simulator's map is right by construction
  registering.check = CheckOptionsWithProgress();
  registering.fit_planes = true;
  const RegisterProjectReport registered =
      RegisterProject(project, *cad, scene, *clicks, project.images_dir, registering);
  if (!registered.success())
    return Fail("eval", "registration: " + registered.registration.message);
  const json check = registered.checked ? CheckSummaryJson(project, registered.check) : json();
  auto db = SpatialDatabase::FromData(std::move(project), std::move(*cad));
  if (!db) return Fail("eval", db.error().message);

  std::vector<WindowTruthInput> windows;
  for (const auto& w : site->windows)
    windows.push_back({w.element, w.asbuilt_corners, w.asbuilt_width_m, w.asbuilt_height_m});
  bool all_found = false;
  const std::vector<Rigid3d> truth = TrueCamFromCadByImage(*site, (*db)->project().map, &all_found);
  if (!all_found)
    return Fail("eval", "the map names keyframe images the site's truth does not have");
  const ExperimentReport r = RunPaperExperiment(**db, windows, truth, options);
  if (!r.ok) return Fail("eval", r.error);
  const std::filesystem::path out_dir = args.Get("--out").value_or("plumbline-eval");
  const std::filesystem::path png = out_dir / "figure6.png";
  if (auto s = WriteFigure6(r, png); !s) return Fail("eval", s.error().message);

  json anova = json::object();
  for (const AnovaRow& a : r.anova)
    anova[a.source == "Sample"         ? "sample"
          : a.source == "Width/Height" ? "width_height"
          : a.source == "Interaction"  ? "interaction"
                                       : "within"] = {
        {"ss", a.ss}, {"df", a.df},     {"ms", a.ms},
        {"f", a.f},   {"p_value", a.p}, {"f_critical", a.f_critical}};
  json j = {{"windows", r.windows},
            {"distances", r.samples.size() / 2},
            {"click_noise_px", options.click_noise_px},
            {"snap_plane_clicks", options.snap_plane_clicks},
            {"alpha", r.alpha},
            {"methods", {{"paper", MethodJson(r.paper)}, {"plane", MethodJson(r.plane)}}},
            {"t_test", {{"width", TJson(r.t_width)}, {"height", TJson(r.t_height)}}},
            {"anova", anova},
            {"figure6", png.string()}};
  if (!own_map) j["keyframe_check"] = check;
  if (args.Has("--json")) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "The paper's experiment on %s: %d windows, %zu distances per method, clicks with %.2f px "
      "noise\n\n",
      site->dir.c_str(), r.windows, r.samples.size() / 2, options.click_noise_px);
  std::printf("Table 1. t-test on widths, unequal variances    paper method   plane method\n");
  std::printf("  Mean (m)                                      %12.5f   %12.5f\n",
              r.paper.mean_width_m, r.plane.mean_width_m);
  std::printf("  t Stat %.5f   t Critical two-tail %.5f   P two-tail %.3g\n\n", r.t_width.t,
              r.t_width.t_critical, r.t_width.p_two_tail);
  std::printf("Table 2. t-test on heights, unequal variances   paper method   plane method\n");
  std::printf("  Mean (m)                                      %12.5f   %12.5f\n",
              r.paper.mean_height_m, r.plane.mean_height_m);
  std::printf("  t Stat %.5f   t Critical two-tail %.5f   P two-tail %.3g\n\n", r.t_height.t,
              r.t_height.t_critical, r.t_height.p_two_tail);
  std::printf("Table 3. Two-factor ANOVA with replication (alpha %.2f)\n  %-14s %12s %12s %12s\n",
              r.alpha, "Source", "F", "P-value", "F crit");
  for (const AnovaRow& a : r.anova)
    if (a.source != "Within")
      std::printf("  %-14s %12.5f %12.3g %12.5f\n", a.source.c_str(), a.f, a.p, a.f_critical);
  std::printf("\n  %-14s %10s %12s %12s %12s\n", "method", "MSE cm^2", "std width", "std height",
              "std combined");
  for (const auto& [name, m] : {std::pair{"paper", r.paper}, std::pair{"plane", r.plane}})
    std::printf("  %-14s %10.3f %12.3f %12.3f %12.3f\n", name, m.mse_cm2, m.std_width_cm,
                m.std_height_cm, m.std_combined_cm);
  std::printf("\nFigure 6: %s\n", png.c_str());
  return 0;
}

}  // namespace plumbline::cli
