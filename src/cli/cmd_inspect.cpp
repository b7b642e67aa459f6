// plumbline inspect: every window of the model measured in its best views and compared with the
// design; inspection.json and inspection.csv. With --truth SITE_DIR (a synthetic site) the result
// is also checked against the as-built ground truth.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/eval/site_truth.hpp"
#include "plumbline/metric/inspect.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline::cli {
namespace {

using nlohmann::json;

std::vector<InspectionTruth> SiteTruth(const Site& site, const std::vector<bool>& seen_whole) {
  std::vector<InspectionTruth> out;
  for (std::size_t i = 0; i < site.windows.size(); ++i)
    out.push_back({site.windows[i].element, site.windows[i].asbuilt_width_m,
                   site.windows[i].asbuilt_height_m, seen_whole[i]});
  return out;
}

// Against the truth of which keyframe truly shows which window whole ([window][site keyframe]):
// of the windows some keyframe shows whole, how many get a top-ranked view that truly shows them
// whole, and how many views `inspect` measured that do not truly show their window whole.
json ViewsAgainstTruth(const SpatialDatabase& db, const Site& site,
                       const std::vector<std::vector<bool>>& whole, const InspectionReport& r) {
  std::map<std::string, std::size_t> site_keyframe;  // by image file name
  for (std::size_t k = 0; k < site.keyframes.size(); ++k)
    site_keyframe[std::filesystem::path(site.keyframes[k].image).filename().string()] = k;
  std::map<std::int64_t, std::string> image_of;
  for (const Keyframe& k : db.project().map.keyframes)
    image_of[k.id] = std::filesystem::path(k.image).filename().string();
  auto truly_whole = [&](std::size_t w, std::int64_t keyframe) {
    const auto it = site_keyframe.find(image_of[keyframe]);
    return it != site_keyframe.end() && whole[w][it->second];
  };
  QueryOptions top;
  top.top_k = 1;
  int seen = 0, top_whole = 0, measured_views = 0, wrong_views = 0;
  json without = json::array();
  for (std::size_t w = 0; w < site.windows.size(); ++w) {
    int element = -1;
    for (std::size_t e = 0; e < db.cad().elements.size(); ++e)
      if (db.cad().elements[e].name == site.windows[w].element) element = static_cast<int>(e);
    if (element < 0) continue;
    if (std::any_of(whole[w].begin(), whole[w].end(), [](bool b) { return b; })) {
      ++seen;
      const std::vector<RankedView> views = RankViews(db, element, top);
      if (!views.empty() && truly_whole(w, views[0].keyframe))
        ++top_whole;
      else
        without.push_back(site.windows[w].element);
    }
    for (const WindowInspection& wi : r.windows)
      if (wi.element == site.windows[w].element && wi.measured)
        for (std::int64_t k : wi.keyframes) {
          ++measured_views;
          wrong_views += !truly_whole(w, k);
        }
  }
  return {{"seen_whole", seen},
          {"top_view_truly_whole", top_whole},
          {"seen_whole_without_a_true_top_view", without},
          {"views_measured", measured_views},
          {"views_measured_not_truly_showing_it_whole", wrong_views}};
}

// The windows whose inspection failed (an unreadable image, ...), one a line on stderr: one window
// failing does not stop the others (inspect.hpp).
void PrintFailedWindows(const InspectionReport& r) {
  for (const WindowInspection& w : r.windows)
    if (w.reason.rfind("failed: ", 0) == 0)
      std::fprintf(stderr, "inspect: %s %s\n", w.element.c_str(), w.reason.c_str());
}

}  // namespace

int RunInspect(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2,
                         {"--out", "--tolerance", "--views", "--truth", "--threads", "--flight"},
                         {"--help", "--quiet"}, &args);
      !e.empty())
    return Fail("inspect", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout
        << "usage: plumbline inspect PROJECT [--out DIR] [--tolerance M] [--views N] [--truth "
           "SITE_DIR]\n"
           "                         [--threads N] [--flight DATE|N]\n"
           "  measures every window of the model in its best views (detected corners on the "
           "plane)\n"
           "  and flags those whose width or height differs from the design by more than the\n"
           "  tolerance (default 0.02 m); writes DIR/inspection.json and DIR/inspection.csv\n"
           "  (default DIR: PROJECT's name + '-inspection', beside it). --views: views averaged "
           "per\n"
           "  window (default 3). --truth: check against a synthetic site's ground truth.\n"
           "  --threads: windows measured at once (default 0: every core, at most 8).\n";
    return args.Has("--help") ? 0 : 1;
  }
  InspectOptions options;
  if (auto t = args.Get("--tolerance"))
    if (!ParseDouble(*t, &options.tolerance_m))
      return Fail("inspect", "--tolerance needs a length in metres >= 0");
  if (auto v = args.Get("--views")) {
    long n = 0;
    if (!ParseInt(*v, &n) || n < 1 || n > 100)
      return Fail("inspect", "--views needs a number from 1 to 100");
    options.views = static_cast<int>(n);
    options.max_views_tried = std::max(options.max_views_tried, options.views + 5);
  }
  if (auto t = args.Get("--threads")) {
    long n = 0;
    if (!ParseInt(*t, &n) || n < 0 || n > 256)
      return Fail("inspect", "--threads needs a number from 0 (every core) to 256");
    options.threads = static_cast<int>(n);
  }
  if (auto s = options.Check(); !s) return Fail("inspect", s.error().message);
  const std::filesystem::path project = args.positional[0];
  std::optional<Site> site;
  if (auto t = args.Get("--truth")) {
    auto s = LoadSite(*t);
    if (!s) return Fail("inspect", s.error().message);
    if (!s->has_ground_truth)
      return Fail("inspect", s->dir.string() + ": the site has no ground_truth.json");
    site = std::move(*s);
  }
  const bool quiet = args.Has("--quiet");
  if (!quiet) std::fprintf(stderr, "opening %s\n", project.c_str());
  auto db = SpatialDatabase::Open(project, args.Get("--flight").value_or(""));
  if (!db) return Fail("inspect", db.error().message);
  if (!quiet)
    options.progress = [](int done, int total) {
      std::fprintf(stderr, "\rinspecting windows %d/%d", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
  const InspectionReport r = InspectWindows(**db, options);
  if (!r.ok) return Fail("inspect", r.error);
  PrintFailedWindows(r);
  const std::filesystem::path out = args.Get("--out").value_or(
      (project.parent_path() / (project.stem().string() + "-inspection")).string());
  if (auto s = WriteInspection(r, out); !s) return Fail("inspect", s.error().message);

  json summary = {{"windows", r.windows.size()},
                  {"measured", r.measured},
                  {"not_measured", r.windows.size() - r.measured},
                  {"flagged", r.flagged},
                  {"tolerance_m", r.tolerance_m},
                  {"mean_deviation_width_m", r.mean_deviation_width_m},
                  {"mean_deviation_height_m", r.mean_deviation_height_m},
                  {"inspection_json", (out / "inspection.json").string()},
                  {"inspection_csv", (out / "inspection.csv").string()}};
  if (site) {
    auto by_keyframe = WindowsSeenWholeBy(*site);
    if (!by_keyframe) return Fail("inspect", by_keyframe.error().message);
    std::vector<bool> seen_whole;
    for (const std::vector<bool>& row : *by_keyframe)
      seen_whole.push_back(std::any_of(row.begin(), row.end(), [](bool b) { return b; }));
    const std::vector<bool>* seen = &seen_whole;
    const InspectionCheck c = CheckInspection(r, SiteTruth(*site, *seen));
    summary["truth"] = {{"seen_whole", c.seen_whole},
                        {"seen_whole_measured", c.seen_whole_measured},
                        {"missed", c.missed},
                        {"truly_deviating", c.truly_deviating},
                        {"correct_flags", c.correct_flags},
                        {"false_flags", c.false_flags},
                        {"missed_flags", c.missed_flags},
                        {"max_abs_width_error_m", c.max_abs_width_error_m},
                        {"max_abs_height_error_m", c.max_abs_height_error_m},
                        {"rms_width_error_m", c.rms_width_error_m},
                        {"rms_height_error_m", c.rms_height_error_m}};
    summary["truth"]["views"] = ViewsAgainstTruth(**db, *site, *by_keyframe, r);
  }
  std::cout << summary.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
