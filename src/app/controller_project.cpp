// The Controller's File > New project, Locate... and recent projects (issue 12 item 3), and how
// an opened project file lands whatever it is (registered, unregistered, inputs missing).
#include <cstdio>

#include "controller.hpp"
#include "glm_eigen.hpp"

namespace plumbline::app {
namespace {

bool Exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : "; ") + l;
  return out;
}

}  // namespace

void Controller::AdoptOpening(ProjectOpening opening) {
  ProjectDialogs& d = s_.dialogs;
  if (opening.kind == ProjectOpening::Kind::kMissingInputs) {
    // Nothing opens: the project that was open stays, the prompt asks where the inputs went.
    d.locate = LocatePrompt{};
    d.locate.open = true;
    d.locate.project = opening.path;
    d.locate.flight = opening.flight;
    d.locate.missing = std::move(opening.missing);
    RememberRecent(opening.path);
    s_.status = std::filesystem::path(opening.path).filename().string() + ": " +
                (d.locate.missing.size() == 1 ? "its " + d.locate.missing[0].input + " is"
                                              : std::string("its inputs are")) +
                " not where it says: Locate...";
    return;
  }
  // Measured or marked while it loaded: the open project stays, with its work.
  if (std::string why = UnsavedWork("open " + opening.path); !why.empty()) return ReportError(why);
  d.locate = LocatePrompt{};
  if (d.browser.field == BrowseField::kLocateModel || d.browser.field == BrowseField::kLocateImages)
    d.browser.open = false;
  if (opening.kind == ProjectOpening::Kind::kRegistered) return Adopt(std::move(opening.opened));
  AdoptSession(opening.session, std::move(opening.mesh), opening.path);
  s_.open_path_input = opening.path;
  RememberRecent(opening.path);
  s_.status = opening.path + " is not registered yet: click 4 corners of an entity on the model";
}

void Controller::AdoptSession(std::shared_ptr<const WizardSession> session, ModelMesh mesh,
                              std::string out_path) {
  WizardState& w = s_.wizard;
  // The project that was open closes: its model and map are not the session's, and nothing that
  // was running for it (an image, a texturing run, a registration) may land on the session.
  CancelProjectJobs();
  LeaveFlyThrough();
  s_.texturing.ResetKeepingOptions();
  s_.region = InspectionRegion{};
  s_.pending = PendingMeasurement{};
  s_.measurements_unsaved = false;
  ++revision_;
  s_.db.reset();
  ++s_.db_generation;
  ResetFlights();
  s_.project_path.clear();
  ClearSelection();
  s_.shown = ShownKeyframe{};
  s_.measurements.clear();
  s_.keyframe_index_by_id.clear();
  const std::string site_input = w.site_input;
  w = WizardState{};
  w.site_input = site_input;
  w.session = std::move(session);
  w.out_path = std::move(out_path);
  w.clicks_path = DefaultClicksPath(w.out_path);
  model_edges_ = mesh.edge_positions;
  mesh_to_upload_ = std::move(mesh);
  const Eigen::AlignedBox3d box = w.session->cad.Bounds();
  s_.camera.SetUp(Glm(w.session->cad.up_axis));
  if (!box.isEmpty()) s_.camera.Fit(Glm(box.min()), Glm(box.max()));
  s_.mode = Mode::kRegister;
  ShowKeyframe(w.keyframe_index);
}

void Controller::ShowNewProject() {
  s_.dialogs.new_project.open = true;
  for (RecentProject& r : s_.dialogs.recent) r.exists = Exists(r.path);
}

void Controller::SetNewProjectForm(NewProjectForm form) {
  s_.dialogs.new_project.form = std::move(form);
}

void Controller::CloseNewProject() {
  NewProjectDialog& n = s_.dialogs.new_project;
  if (n.creating) return CancelCreateProject();
  n.open = false;
  const BrowseField field = s_.dialogs.browser.field;
  if (field != BrowseField::kLocateModel && field != BrowseField::kLocateImages &&
      field != BrowseField::kOpen)
    s_.dialogs.browser.open = false;
}

void Controller::CreateProject() {
  NewProjectDialog& n = s_.dialogs.new_project;
  n.open = true;
  if (n.creating) return;
  n.error.clear();
  // The checks that need no file read answer at once; the rest run on the job.
  if (Status s = CheckNewProjectForm(n.form); !s.ok()) {
    n.error = s.error().message;
    return ReportError("new project: " + n.error);
  }
  // The new project replaces the open one when it opens.
  if (std::string why = UnsavedWork("new project"); !why.empty()) {
    n.error = why;
    return ReportError(why);
  }
  // Pressing Create again answers the errors on show: the banner keeps to this attempt's.
  s_.errors_dismissed = s_.errors.size();
  n.creating = true;
  n.cancelling = false;
  n.stage = "starting";
  n.done = n.total = 0;
  n.seconds = 0;
  create_progress_ = std::make_shared<JobProgress>();
  auto progress = create_progress_;
  const NewProjectForm form = n.form;
  s_.status = "creating " + form.project + " ...";
  create_job_.Start("creating " + form.project, [form, progress]() {
    return CreateNewProject(form, ColmapOptions{}, *progress);
  });
}

void Controller::CancelCreateProject() {
  NewProjectDialog& n = s_.dialogs.new_project;
  if (!n.creating || !create_progress_) return;
  // The job stops at its next check and says "cancelled"; nothing is written.
  create_progress_->Cancel();
  n.cancelling = true;
  s_.status = "cancelling the new project ...";
}

void Controller::LoadRecentProjects() {
  s_.dialogs.recent_file = RecentProjectsFile().string();
  s_.dialogs.recent = app::LoadRecentProjects(s_.dialogs.recent_file);
}

void Controller::RememberRecent(const std::string& path) {
  AddRecentProject(s_.dialogs.recent, path);
  if (Status saved = SaveRecentProjects(s_.dialogs.recent, s_.dialogs.recent_file); !saved.ok())
    s_.status =
        "recent projects not kept: " + saved.error().message;  // a convenience, not an error
}

void Controller::OpenRecent(std::size_t index) {
  if (index >= s_.dialogs.recent.size()) return;
  const RecentProject r = s_.dialogs.recent[index];
  if (!Exists(r.path)) {
    s_.dialogs.recent[index].exists = false;
    return ReportError("open: " + r.path +
                       ": file not found (a recent project that was moved or deleted)");
  }
  s_.dialogs.new_project.open = false;
  s_.open_path_input = r.path;
  OpenProject(r.path);
}

void Controller::Browse(BrowseField field, const std::string& start) {
  OpenBrowser(s_.dialogs.browser, field, start);
}

void Controller::BrowserClick(const std::string& name) {
  app::BrowserClick(s_.dialogs.browser, name);
}

void Controller::BrowserDoubleClick(const std::string& name) {
  FileBrowser& b = s_.dialogs.browser;
  if (std::optional<std::string> picked = app::BrowserDoubleClick(b, name)) {
    b.selected = name;
    BrowserChoose();
  }
}

void Controller::BrowserChoose() {
  FileBrowser& b = s_.dialogs.browser;
  NewProjectForm& f = s_.dialogs.new_project.form;
  const std::optional<std::string> picked = app::BrowserChoose(b, f.project);
  if (!picked) {
    s_.status = b.error.empty() ? "choose: click a file first" : b.error;
    return;
  }
  b.open = false;
  switch (b.field) {
    case BrowseField::kModel:
      f.model = *picked;
      break;
    case BrowseField::kImages:
      f.images = *picked;
      break;
    case BrowseField::kMap:
      f.map = *picked;
      break;
    case BrowseField::kProject:
      f.project = *picked;
      break;
    case BrowseField::kLocateModel:
      return Relink("model", *picked);
    case BrowseField::kLocateImages:
      return Relink("images", *picked);
    case BrowseField::kOpen:
      return OpenFile(*picked);
  }
  s_.status = std::string(BrowseFieldName(b.field)) + ": " + *picked;
}

void Controller::CloseBrowser() { s_.dialogs.browser.open = false; }

void Controller::Relink(const std::string& input, const std::string& path) {
  LocatePrompt& l = s_.dialogs.locate;
  if (!l.open) return ReportError("relink: no project is waiting for its inputs");
  if (input != "model" && input != "images")
    return ReportError("relink: '" + input + "' is not model or images");
  if (path.empty())
    return ReportError("relink: give the " + input + (input == "model" ? " file" : " folder"));
  if (l.relinking) return;
  if (std::string why = UnsavedWork("relink"); !why.empty()) return ReportError(why);
  s_.errors_dismissed = s_.errors.size();  // as for Create: the banner keeps to this attempt's
  l.relinking = true;
  l.error.clear();
  RelinkInputs in;
  (input == "model" ? in.model : in.images_dir) = path;
  const std::string project = l.project, flight = l.flight;
  s_.status = "checking " + path + " ...";
  relink_job_.Start("checking " + path, [project, in, flight]() -> Result<ProjectOpening> {
    std::vector<std::string> done;
    return RelinkAndOpen(project, in, &done, flight);
  });
}

void Controller::CloseLocate() {
  s_.dialogs.locate.open = false;
  FileBrowser& b = s_.dialogs.browser;
  if (b.field == BrowseField::kLocateModel || b.field == BrowseField::kLocateImages) b.open = false;
}

void Controller::PollProjectJobs() {
  NewProjectDialog& n = s_.dialogs.new_project;
  if (create_job_.busy() && create_progress_) {
    create_progress_->Get(&n.stage, &n.done, &n.total);
    n.seconds = create_job_.seconds();
  }
  if (std::optional<Result<CreatedProject>> r = create_job_.Poll()) {
    n.creating = false;
    const bool cancelled = n.cancelling;
    n.cancelling = false;
    if (!r->ok() && cancelled && r->error().message == "cancelled") {
      s_.status = "new project cancelled: nothing was written";
    } else if (!r->ok()) {
      n.error = r->error().message;
      ReportError("new project: " + n.error);
    } else {
      n.open = false;
      CloseBrowser();
      const std::vector<std::string> notes = r->value().notes;
      AdoptOpening(std::move(r->value().opening));
      if (!notes.empty()) s_.status += " (" + Joined(notes) + ")";
    }
  }
  if (std::optional<Result<ProjectOpening>> r = relink_job_.Poll()) {
    LocatePrompt& l = s_.dialogs.locate;
    l.relinking = false;
    if (!r->ok()) {
      l.error = r->error().message;
      return ReportError("relink: " + l.error);
    }
    AdoptOpening(std::move(r->value()));
  }
}

}  // namespace plumbline::app
