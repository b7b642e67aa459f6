// plumbline eval click-faults: faulty registration clicks on a synthetic site (issue 15, item 6;
// eval/click_faults.hpp) — how many are refused, accepted and right, or accepted and wrong.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/eval/click_faults.hpp"

namespace plumbline::cli {
namespace {

nlohmann::json CaseJson(const ClickFaultCase& c) {
  nlohmann::json j{{"kind", c.kind},
                   {"name", c.name},
                   {"keyframe", c.keyframe},
                   {"outcome", ClickFaultOutcomeName(c.outcome)},
                   {"p3p_max_residual_px", c.p3p_max_residual_px},
                   {"horn_rms_rel", c.horn_rms_rel},
                   {"refine_inlier_fraction", c.refine_inlier_fraction},
                   {"refine_click_max_px", c.refine_click_max_px},
                   {"click_spread", c.click_spread},
                   {"corner_offset_rel", c.corner_offset_rel},
                   {"map_on_model_fraction", c.map_on_model_fraction},
                   {"hidden_corners", c.hidden_corners},
                   {"image_up_angle_deg", c.image_up_angle_deg}};
  if (c.outcome == ClickFaultOutcome::kRefused) {
    j["message"] = c.message;
  } else {
    j["rotation_error_deg"] = c.errors.rotation_error_deg;
    j["center_error_m"] = c.errors.center_error_m;
    j["scale_error_rel"] = c.errors.scale_error_rel;
  }
  return j;
}

const std::vector<std::string> kKinds{"true",      "swap",      "cad order",
                                      "neighbour", "collinear", "unseen keyframe"};

nlohmann::json ReportJson(const ClickFaultReport& r) {
  nlohmann::json j{{"keyframes", r.keyframes_used}, {"skipped", r.skipped}};
  for (const std::string& kind : kKinds) {
    const ClickFaultCounts n = CountClickFaults(r, kind);
    j["counts"][kind] = {
        {"cases", n.cases}, {"refused", n.refused}, {"right", n.right}, {"wrong", n.wrong}};
  }
  const ClickFaultCounts f = CountClickFaults(r, "faulty");
  j["counts"]["faulty"] = {
      {"cases", f.cases}, {"refused", f.refused}, {"right", f.right}, {"wrong", f.wrong}};
  j["cases"] = nlohmann::json::array();
  for (const ClickFaultCase& c : r.cases) j["cases"].push_back(CaseJson(c));
  return j;
}

void PrintTable(const ClickFaultReport& r) {
  std::printf("%-16s %6s %8s %6s %6s\n", "kind", "cases", "refused", "right", "WRONG");
  for (const std::string& kind : kKinds) {
    const ClickFaultCounts n = CountClickFaults(r, kind);
    std::printf("%-16s %6d %8d %6d %6d\n", kind.c_str(), n.cases, n.refused, n.right, n.wrong);
  }
  const ClickFaultCounts f = CountClickFaults(r, "faulty");
  std::printf("%-16s %6d %8d %6d %6d\n", "all faults", f.cases, f.refused, f.right, f.wrong);
  std::printf(
      "(keyframes faulted: %d; faults not made, the neighbour's corner outside the image: "
      "%d)\n\n",
      r.keyframes_used, r.skipped);
  for (const ClickFaultCase& c : r.cases) {
    std::printf("kf %-4lld %-42s %-7s ", static_cast<long long>(c.keyframe), c.name.c_str(),
                ClickFaultOutcomeName(c.outcome));
    if (c.outcome == ClickFaultOutcome::kRefused)
      std::printf("%s\n", c.message.c_str());
    else
      std::printf("rot %.4f deg, centre %.4f m\n", c.errors.rotation_error_deg,
                  c.errors.center_error_m);
  }
}

}  // namespace

int RunEvalClickFaults(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--keyframes", "--draws", "--seed", "--method"},
                         {"--json", "--without-click-checks", "--help"}, &args);
      !e.empty())
    return Fail("eval click-faults", e);
  if (args.Has("--help") || args.positional.size() != 2) {
    std::cout << "usage: plumbline eval click-faults SITE_DIR [--keyframes N] [--draws N] "
                 "[--seed S] [--method paper|refined]\n"
                 "       [--without-click-checks] [--json]\n"
                 "  registers the site's true clicks and faulty ones (pixels swapped, CAD order "
                 "changed, a click\n"
                 "  on the neighbouring window, collinear pixels, a keyframe that does not see "
                 "the window)\n"
                 "  and counts refused / accepted and right / accepted and WRONG.\n";
    return args.Has("--help") ? 0 : 1;
  }
  ClickFaultOptions o;
  long n = 0;
  if (auto s = args.Get("--keyframes"); s && (!ParseInt(*s, &n) || n < 1))
    return Fail("eval click-faults", "--keyframes needs a number >= 1");
  if (args.Get("--keyframes")) o.keyframes = static_cast<int>(n);
  if (auto s = args.Get("--draws"); s && (!ParseInt(*s, &n) || n < 1))
    return Fail("eval click-faults", "--draws needs a number >= 1");
  if (args.Get("--draws")) o.true_draws = static_cast<int>(n);
  if (auto s = args.Get("--seed"); s && (!ParseInt(*s, &n) || n < 0))
    return Fail("eval click-faults", "--seed needs a number >= 0");
  if (args.Get("--seed")) o.seed = static_cast<std::uint64_t>(n);
  if (auto m = args.Get("--method")) o.registration.method = *m;
  o.without_click_checks = args.Has("--without-click-checks");
  auto site = LoadSite(args.positional[1]);
  if (!site) return Fail("eval click-faults", site.error().message);
  auto report = EvaluateClickFaults(*site, o);
  if (!report) return Fail("eval click-faults", report.error().message);
  if (args.Has("--json"))
    std::cout << ReportJson(*report).dump(2) << "\n";
  else
    PrintTable(*report);
  return 0;
}

}  // namespace plumbline::cli
