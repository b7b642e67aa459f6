// The Controller's findings (issue 14 item 4): Inspect all on a Job with a progress bar, the
// colours it gives the model, and Export BCF / Report (WriteReport, as `plumbline report` does)
// into <project>-report beside the project.
#include <cstdio>

#include "controller.hpp"

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

// <project folder>/<project stem>-report, absolute.
fs::path ReportFolder(const std::string& project_path) {
  std::error_code ec;
  const fs::path project = fs::absolute(project_path, ec).lexically_normal();
  return project.parent_path() / (project.stem().string() + "-report");
}

// "wrote /x/tiny.bcfzip (3 topics)", "wrote /x/index.html and /x/windows.csv"; and the note.
std::string WrittenMessage(const ReportResult& r) {
  std::vector<std::string> files;
  if (!r.bcf.empty())
    files.push_back(r.bcf.string() + " (" + std::to_string(r.topics) +
                    (r.topics == 1 ? " topic)" : " topics)"));
  if (!r.html.empty()) files.push_back(r.html.string());
  if (!r.csv.empty()) files.push_back(r.csv.string());
  std::string text = files.empty() ? std::string("nothing written") : "wrote ";
  for (std::size_t i = 0; i < files.size(); ++i)
    text += (i == 0 ? "" : i + 1 == files.size() ? " and " : ", ") + files[i];
  if (!r.note.empty()) text += " (" + r.note + ")";
  return text;
}

}  // namespace

void Controller::SetInspectOptions(double tolerance_m, bool bcf_every_measured) {
  s_.inspect.tolerance_m = tolerance_m;
  s_.inspect.bcf_every_measured = bcf_every_measured;
}

void Controller::InspectAll() {
  if (!s_.db) return ReportError("inspect all: no project is open");
  if (inspect_job_.busy()) return;
  InspectOptions options;
  options.tolerance_m = s_.inspect.tolerance_m;
  if (Status s = options.Check(); !s) return ReportError("inspect all: " + s.error().message);
  inspect_progress_ = std::make_shared<JobProgress>();
  auto progress = inspect_progress_;
  options.progress = [progress](int done, int total) { progress->Set("windows", done, total); };
  InspectAllState& in = s_.inspect;
  in.running = true;
  in.done = in.total = 0;
  in.seconds = 0;
  s_.status = "inspecting every window ...";
  auto db = s_.db;
  inspect_job_.Start("inspecting windows", [db, options]() -> Result<InspectionReport> {
    InspectionReport report = InspectWindows(*db, options);
    if (!report.ok) return Error{report.error};
    return report;
  });
}

void Controller::AdoptInspection(InspectionReport report) {
  InspectAllState& in = s_.inspect;
  in.run_seconds = inspect_job_.seconds();
  in.report = std::make_shared<const InspectionReport>(std::move(report));
  in.colouring = ColourInspection(s_.db->cad(), *in.report);
  ++in.revision;
  char text[200];
  std::snprintf(text, sizeof(text),
                "inspected %zu windows in %.1f s: %d measured, %d over %.1f cm, %d not measured",
                in.report->windows.size(), in.run_seconds, in.report->measured, in.colouring.over,
                100 * in.report->tolerance_m, in.colouring.not_measured);
  s_.status = text;
  RefreshElementGroups();
}

void Controller::ExportBcf() { StartExport(true); }
void Controller::ExportReport() { StartExport(false); }

void Controller::StartExport(bool bcf) {
  const char* what = bcf ? "BCF" : "report";
  if (!s_.db) return ReportError(std::string("export ") + what + ": no project is open");
  if (!s_.inspect.report)
    return ReportError(std::string("export ") + what + ": run Inspect all first");
  if (export_job_.busy()) return;
  ReportOptions options;
  options.bcf = bcf;
  options.html = options.csv = !bcf;
  options.site_name = fs::path(s_.project_path).stem().string();
  options.findings.include_within_tolerance = bcf && s_.inspect.bcf_every_measured;
  if (Status s = options.Check(); !s)
    return ReportError(std::string("export ") + what + ": " + s.error().message);
  export_progress_ = std::make_shared<JobProgress>();
  auto progress = export_progress_;
  options.findings.progress = [progress](int done, int total) {
    progress->Set("snapshots", done, total);
  };
  InspectAllState& in = s_.inspect;
  in.exporting = true;
  in.exporting_what = what;
  in.export_done = in.export_total = 0;
  in.export_folder = ReportFolder(s_.project_path).string();
  s_.status = std::string("writing the ") + what + " into " + in.export_folder + " ...";
  auto db = s_.db;
  auto report = in.report;
  const fs::path project = s_.project_path, out = in.export_folder;
  export_job_.Start(std::string("writing the ") + what,
                    [db, report, project, out, options]() -> Result<ReportResult> {
                      ReportResult r = WriteReport(*db, *report, project, out, options);
                      if (!r.ok) return Error{r.error};
                      return r;
                    });
}

void Controller::PollFindings() {
  InspectAllState& in = s_.inspect;
  std::string stage;
  if (inspect_job_.busy() && inspect_progress_) {
    inspect_progress_->Get(&stage, &in.done, &in.total);
    in.seconds = inspect_job_.seconds();
  }
  if (std::optional<Result<InspectionReport>> r = inspect_job_.Poll()) {
    in.running = false;
    if (r->ok()) {
      AdoptInspection(std::move(r->value()));
    } else {
      ReportError("inspect all: " + r->error().message);
    }
  }
  if (export_job_.busy() && export_progress_)
    export_progress_->Get(&stage, &in.export_done, &in.export_total);
  if (std::optional<Result<ReportResult>> r = export_job_.Poll()) {
    in.exporting = false;
    if (r->ok()) {
      in.export_message = WrittenMessage(r->value());
      if (!r->value().bcf.empty()) in.bcf_written = r->value().bcf.string();
      s_.status = in.export_message;
    } else {
      in.export_message = "export " + in.exporting_what + ": " + r->error().message;
      ReportError(in.export_message);
    }
  }
  PollBcf();
  PollStoreys();
}

bool Controller::FindingsIdle() const {
  return !inspect_job_.busy() && !export_job_.busy() && !bcf_job_.busy() && !storeys_job_.busy();
}

void Controller::ResetFindings() {
  inspect_job_.Cancel();
  export_job_.Cancel();
  storeys_job_.Cancel();
  InspectAllState fresh;
  fresh.tolerance_m = s_.inspect.tolerance_m;
  fresh.bcf_every_measured = s_.inspect.bcf_every_measured;
  fresh.revision = s_.inspect.revision + 1;
  s_.inspect = fresh;
  ElementBrowser& e = s_.elements;
  e.storey_by_guid.clear();
  e.storey_order.clear();
  e.storeys_note.clear();
  e.loading_storeys = false;
  e.groups.clear();
  e.shown = 0;
  s_.bcf.chosen = -1;
  s_.bcf.message.clear();
  s_.bcf.selected_guid.clear();
}

}  // namespace plumbline::app
