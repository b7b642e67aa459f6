#include "plumbline/report/report.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "plumbline/bcf/ifc_guid.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/report/html_report.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace fs = std::filesystem;

Status ReportOptions::Check() const {
  if (!bcf && !html && !csv) return Error{"formats: choose at least one of bcf, html, csv"};
  if (site_name.empty() || site_name.find('/') != std::string::npos)
    return Error{"site name '" + site_name + "' cannot name a file"};
  return findings.Check();
}

namespace {

int ExcludedKeyframes(const ProjectData& p) {
  return static_cast<int>(
      std::count_if(p.keyframe_checks.begin(), p.keyframe_checks.end(),
                    [](const KeyframeCheck& c) { return c.state == "excluded"; }));
}

std::optional<IfcTextFacts> IfcFacts(const ProjectData& project, const fs::path& project_file,
                                     std::string* note) {
  const fs::path model = ResolveInputPath(project.cad_model, project_file);
  std::string ext = model.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext != ".ifc") return std::nullopt;
  Result<IfcTextFacts> facts = ReadIfcText(model);
  if (!facts) {
    *note = "the IFC header facts could not be read (" + facts.error().message +
            "); topics name no IfcProject";
    return std::nullopt;
  }
  return std::move(*facts);
}

std::string Millimetres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", m * 1000);
  return buf;
}

// The residuals of `plumbline register`'s stored report, for the summary. Display only: the
// algorithms read the typed RegistrationRecord, never this JSON (docs/data-model.md).
std::vector<std::pair<std::string, std::string>> Residuals(const RegistrationRecord& r) {
  std::vector<std::pair<std::string, std::string>> out;
  const nlohmann::json j = nlohmann::json::parse(r.report_json, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("residuals")) return out;
  const nlohmann::json& res = j["residuals"];
  auto number = [](const nlohmann::json& o, const char* key) -> std::optional<double> {
    if (!o.is_object() || !o.contains(key) || !o[key].is_number()) return std::nullopt;
    return o[key].get<double>();
  };
  if (res.contains("refined")) {
    if (auto v = number(res["refined"], "rms_inlier_distance_m"))
      out.push_back({"map to model, RMS (inliers)", Millimetres(*v)});
    if (auto v = number(res["refined"], "median_surface_distance_m"))
      out.push_back({"map to model, median", Millimetres(*v)});
  }
  if (auto v = number(res, "horn_rms_m"))
    out.push_back({"four corners (Horn), RMS", Millimetres(*v)});
  return out;
}

}  // namespace

ReportResult WriteReport(const SpatialDatabase& db, const InspectionReport& inspection,
                         const fs::path& project_file, const fs::path& out_dir,
                         const ReportOptions& o) {
  ReportResult r;
  auto fail = [&r](std::string message) {
    r.error = std::move(message);
    return r;
  };
  if (Status s = o.Check(); !s) return fail(s.error().message);
  if (!inspection.ok) return fail("the inspection failed: " + inspection.error);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return fail("cannot create the output folder " + out_dir.string() + ": " + ec.message());

  const std::optional<IfcTextFacts> ifc = IfcFacts(db.project(), project_file, &r.note);
  FindingsOptions fo = o.findings;
  if (fo.creation_date.empty()) fo.creation_date = UtcNow();
  // The HTML report shows every measured window's crop; the BCF alone needs only its topics.
  fo.include_within_tolerance = o.html || o.findings.include_within_tolerance;
  const FindingsReport findings = MakeFindings(db, inspection, ifc ? &*ifc : nullptr, fo);
  if (!findings.error.empty()) return fail(findings.error);

  if (o.bcf) {
    BcfArchive archive{o.findings.snapshot.version, {}};
    for (const Finding& f : findings.findings)
      if (f.window->flagged || o.findings.include_within_tolerance)
        archive.topics.push_back(f.topic);
    if (o.measurements) {
      Result<std::vector<BcfTopic>> kept = MeasurementTopics(db, fo);
      if (!kept) return fail(kept.error().message);
      for (BcfTopic& t : *kept) {
        if (ifc && IsIfcGlobalId(ifc->project_guid)) t.ifc_project = ifc->project_guid;
        archive.topics.push_back(std::move(t));
      }
    }
    if (archive.topics.empty()) {
      r.note = "no window is flagged at a tolerance of " + std::to_string(inspection.tolerance_m) +
               " m (" + std::to_string(inspection.measured) + " measured, " +
               std::to_string(inspection.windows.size() - inspection.measured) +
               " not measured): no BCF topic to write";
    } else {
      const fs::path bcf = out_dir / (o.site_name + ".bcfzip");
      if (Status s = WriteBcfZip(archive, bcf); !s) return fail(s.error().message);
      r.bcf = bcf;
      r.topics = static_cast<int>(archive.topics.size());
    }
  }
  if (o.csv) {
    if (Status s = WriteFileAtomic(out_dir / "windows.csv", WindowsCsv(inspection)); !s)
      return fail(s.error().message);
    r.csv = out_dir / "windows.csv";
  }
  if (o.html) {
    ReportSummary summary;
    summary.site = o.site_name;
    summary.created = fo.creation_date;
    summary.author = fo.author;
    summary.cad_model = fs::path(db.project().cad_model).filename().string();
    summary.registration = &db.project().registration;
    summary.residuals = Residuals(db.project().registration);
    summary.keyframes = static_cast<int>(db.project().map.keyframes.size());
    summary.keyframes_excluded = ExcludedKeyframes(db.project());
    if (Status s = WriteHtmlReport(out_dir, summary, inspection, findings.findings); !s)
      return fail(s.error().message);
    r.html = out_dir / "index.html";
  }
  r.ok = true;
  return r;
}

}  // namespace plumbline
