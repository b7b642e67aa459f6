// plumbline report: the findings of an inspection out to the team (issue 14) — a BCF archive that
// BIM tools open (one topic per flagged window, its snapshot the photo that measured it, its camera
// that photo's), an HTML report and a CSV.
#include <cstdio>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/eval/bcf_truth.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/report/report.hpp"

namespace plumbline::cli {
namespace {

Status ParseFormats(const std::string& list, ReportOptions* o) {
  o->bcf = o->html = o->csv = false;
  std::stringstream in(list);
  std::string f;
  while (std::getline(in, f, ',')) {
    if (f == "bcf")
      o->bcf = true;
    else if (f == "html")
      o->html = true;
    else if (f == "csv")
      o->csv = true;
    else
      return Error{"--formats: unknown format '" + f + "' (bcf, html, csv)"};
  }
  return Ok{};
}

void Usage() {
  std::cout
      << "usage: plumbline report PROJECT --out DIR [--formats bcf,html,csv] [--tolerance M]\n"
         "         [--author NAME] [--bcf-version 2.1|3.0] [--all] [--flight DATE|N]\n"
         "  inspects every window (as `plumbline inspect`) and writes the findings:\n"
         "  DIR/<project>.bcfzip  one BCF topic per flagged window: the element selected by\n"
         "                        its IfcGuid, the camera of the photo that measured it (IFC\n"
         "                        world coordinates, Z up, metres), that photo as snapshot\n"
         "  DIR/index.html        the report (summary, every window, crops of the best views)\n"
         "  DIR/windows.csv       the same columns\n"
         "  --tolerance: flag beyond this deviation (default 0.02 m). --all: a BCF topic for\n"
         "  every measured window, within tolerance too (TopicType Information).\n";
}

}  // namespace

int RunReport(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(
          argc, argv, 2,
          {"--out", "--formats", "--tolerance", "--author", "--bcf-version", "--truth", "--flight"},
          {"--help", "--quiet", "--all", "--measurements"}, &args);
      !e.empty())
    return Fail("report", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    Usage();
    return args.Has("--help") ? 0 : 1;
  }
  const auto out = args.Get("--out");
  if (!out) return Fail("report", "--out DIR is required");
  const std::filesystem::path project = args.positional[0];
  ReportOptions options;
  options.site_name = project.stem().string();
  if (auto f = args.Get("--formats"))
    if (Status s = ParseFormats(*f, &options); !s) return Fail("report", s.error().message);
  if (auto a = args.Get("--author")) options.findings.author = *a;
  if (auto v = args.Get("--bcf-version")) {
    Result<BcfVersion> version = ParseBcfVersion(*v);
    if (!version) return Fail("report", "--bcf-version: " + version.error().message);
    options.findings.snapshot.version = *version;
  }
  options.findings.include_within_tolerance = args.Has("--all");
  options.measurements = args.Has("--measurements");
  InspectOptions inspect;
  if (auto t = args.Get("--tolerance"))
    if (!ParseDouble(*t, &inspect.tolerance_m))
      return Fail("report", "--tolerance needs a length in metres >= 0");
  if (Status s = inspect.Check(); !s) return Fail("report", s.error().message);
  if (Status s = options.Check(); !s) return Fail("report", s.error().message);

  const bool quiet = args.Has("--quiet");
  if (!quiet) std::fprintf(stderr, "opening %s\n", project.c_str());
  auto db = SpatialDatabase::Open(project, args.Get("--flight").value_or(""));
  if (!db) return Fail("report", db.error().message);
  if (!quiet) {
    inspect.progress = [](int done, int total) {
      std::fprintf(stderr, "\rinspecting windows %d/%d", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
    options.findings.progress = [](int done, int total) {
      std::fprintf(stderr, "\rsnapshots %d/%d", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  const InspectionReport inspection = InspectWindows(**db, inspect);
  if (!inspection.ok) return Fail("report", inspection.error);
  const ReportResult r = WriteReport(**db, inspection, project, *out, options);
  if (!r.ok) return Fail("report", r.error);
  if (!r.note.empty()) std::fprintf(stderr, "plumbline report: note: %s\n", r.note.c_str());
  nlohmann::json j = {{"windows", inspection.windows.size()},
                      {"measured", inspection.measured},
                      {"flagged", inspection.flagged},
                      {"tolerance_m", inspection.tolerance_m},
                      {"topics", r.topics},
                      {"bcf_version", BcfVersionName(options.findings.snapshot.version)}};
  j["bcf"] = r.bcf.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.bcf.string());
  j["html"] = r.html.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.html.string());
  j["csv"] = r.csv.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.csv.string());
  if (!r.note.empty()) j["note"] = r.note;
  if (auto t = args.Get("--truth"); t && !r.bcf.empty()) {
    Result<Site> site = LoadSite(*t);
    if (!site) return Fail("report", site.error().message);
    Result<BcfArchive> written = ReadBcf(r.bcf);
    if (!written)
      return Fail("report", "reading back " + r.bcf.string() + ": " + written.error().message);
    const BcfCameraTruth c =
        CheckBcfAgainstTruth(*written, inspection, **db, *site, options.findings.snapshot);
    j["truth"] = {{"topics_checked", c.topics},
                  {"corners", c.corners},
                  {"camera_rms_px", c.rms_px},
                  {"camera_max_px", c.max_px},
                  {"problems", c.problems}};
  }
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
