// The registration wizard's actions (paper section 5.1) and how their background work lands.
#include <cmath>
#include <cstdio>

#include "controller.hpp"
#include "corner_snap_hook.hpp"
#include "glm_eigen.hpp"
#include "plumbline/project/project_paths.hpp"
#include "wizard_place.hpp"

namespace plumbline::app {
namespace {

std::string Fixed(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

}  // namespace

std::filesystem::path Controller::ImagePathOf(int k) const {
  if (s_.db) return s_.db->ImagePath(static_cast<std::size_t>(k));
  if (!s_.wizard.session) return {};
  return std::filesystem::path(s_.wizard.session->images_dir) /
         s_.wizard.session->map.keyframes[k].image;
}

int Controller::KeyframeCount() const {
  const SlamMap* map = ShownMap(s_);
  return map ? static_cast<int>(map->keyframes.size()) : 0;
}

void Controller::OpenSite(const std::string& site_dir) {
  if (site_dir.empty()) return ReportError("register: no site folder given");
  if (std::string why = UnsavedWork("register"); !why.empty()) return ReportError(why);
  // The last thing asked for is what opens: a project still loading is dropped.
  if (open_job_.busy()) {
    open_job_.Cancel();
    s_.opening = false;
  }
  s_.wizard.opening = true;
  s_.status = "opening site " + site_dir + " ...";
  site_job_.Start("opening site " + site_dir, [site_dir]() -> Result<OpenedSite> {
    Result<std::shared_ptr<const WizardSession>> session = OpenSiteSession(site_dir);
    if (!session.ok()) return session.error();
    OpenedSite opened{std::move(*session), {}};
    opened.mesh = BuildModelMesh(opened.session->cad);
    if (opened.mesh.triangle_count() == 0)
      return Error{site_dir + ": the CAD model " + opened.session->cad_model +
                   " has no triangles to show"};
    return opened;
  });
}

void Controller::RegisterOpenProject() {
  if (!s_.db) return ReportError("register: no project is open");
  if (s_.wizard.saving) return ReportError("register: the registered project is still being saved");
  if (s_.db->project().map.keyframes.size() < 2)
    return ReportError("register: the project's map has " +
                       std::to_string(s_.db->project().map.keyframes.size()) +
                       " keyframes; registration needs two");
  // The wizard's clicks are on the CAD model, not the textured one.
  LeaveFlyThrough();
  wizard_job_.Cancel();  // a run for what was registered before
  wizard_job_session_.reset();
  s_.wizard = WizardState{};
  s_.wizard.session = SessionFromProject(s_.db->project(), s_.db->cad(), s_.project_path);
  s_.wizard.out_path = s_.project_path;
  s_.wizard.clicks_path = DefaultClicksPath(s_.project_path);
  s_.mode = Mode::kRegister;
  ShowKeyframe(0);
  s_.status = "register the project again: click 4 corners of an entity on the model";
}

void Controller::WizardClickModel(double x, double y) {
  WizardState& w = s_.wizard;
  if (!w.session) return ReportError("register: open a site first (Registration panel)");
  if (w.running) {
    s_.status = "register: wait for the registration to finish";
    return;
  }
  if (w.cad_points.size() >= 4) {
    s_.status = "4 model corners are set: Undo to change one";
    return;
  }
  const PickRay ray = s_.camera.RayThrough(x, y, s_.view3d);
  const std::optional<SnappedVertex> v =
      SnapToVertex(*w.session, Eig(ray.origin_in_cad), Eig(ray.direction_in_cad));
  if (!v) {
    s_.status = "no model under the cursor";
    return;
  }
  w.cad_points.push_back(v->vertex_in_cad);
  w.cad_elements.push_back(v->element);
  w.has_result = false;
  s_.status = "model corner " + std::to_string(w.cad_points.size()) + " on " +
              w.session->cad.elements[v->element].name + " (snapped " +
              Fixed("%.3f", v->snap_distance_m) + " m to its vertex)";
}

void Controller::WizardClickImage(const Eigen::Vector2d& clicked_px) {
  WizardState& w = s_.wizard;
  if (!w.session || !s_.shown.loaded || s_.shown.index != w.keyframe_index) return;
  if (w.running) {
    s_.status = "register: wait for the registration to finish";
    return;
  }
  if (w.pixels.size() >= 4) {
    s_.status = "4 image corners are set: Undo to change one";
    return;
  }
  if (clicked_px.x() < -0.5 || clicked_px.y() < -0.5 || clicked_px.x() > s_.shown.width - 0.5 ||
      clicked_px.y() > s_.shown.height - 0.5) {
    s_.status = "the click is outside the image";
    return;
  }
  Eigen::Vector2d px = clicked_px;
  std::string note;
  if (s_.layers.corner_snap) {
    const SnappedClick snapped =
        SnapClickToCorner(shown_gray_, px, s_.shown.windows_done ? &s_.shown.windows : nullptr);
    px = snapped.pixel;
    note = "; " + snapped.note;
  }
  w.pixels.push_back(px);
  w.has_result = false;
  s_.status = "image corner " + std::to_string(w.pixels.size()) + " at (" + Fixed("%.2f", px.x()) +
              ", " + Fixed("%.2f", px.y()) + ")" + note;
}

void Controller::WizardUndo() {
  WizardState& w = s_.wizard;
  // The running registration's result is for these clicks.
  if (w.running) {
    s_.status = "register: wait for the registration to finish";
    return;
  }
  // Image clicks follow the model clicks, so the newest is an image click when there are as many.
  if (!w.pixels.empty() && w.pixels.size() >= w.cad_points.size()) {
    w.pixels.pop_back();
  } else if (!w.cad_points.empty()) {
    w.cad_points.pop_back();
    w.cad_elements.pop_back();
  }
  w.has_result = false;
}

void Controller::WizardReset() {
  WizardState& w = s_.wizard;
  if (w.running) {
    s_.status = "register: wait for the registration to finish";
    return;
  }
  w.cad_points.clear();
  w.cad_elements.clear();
  w.pixels.clear();
  w.has_result = false;
  w.result.reset();
}

void Controller::WizardRun() {
  WizardState& w = s_.wizard;
  if (!w.ready())
    return ReportError(
        "register: click 4 corners on the model and the same 4 in the keyframe first");
  RegistrationClicks clicks;
  clicks.keyframe = w.session->map.keyframes[w.keyframe_index].id;
  for (int i = 0; i < 4; ++i)
    clicks.cad_points[i] = w.cad_points[i], clicks.pixels[i] = w.pixels[i];
  w.running = true;
  auto session = w.session;
  wizard_job_session_ = session;
  auto edges = model_edges_;
  if (session->kind == WizardKind::kPlace) {
    s_.status = "placing ...";
    wizard_job_.Start("placing", [session, clicks, edges]() {
      return RunWizardPlacement(*session, clicks, edges);
    });
    return;
  }
  s_.status = "registering ...";
  wizard_job_.Start("registering", [session, clicks, edges]() {
    return RunWizardRegistration(*session, clicks, edges);
  });
}

void Controller::WizardAccept(const std::string& path) {
  WizardState& w = s_.wizard;
  if (!w.has_result || !w.result || !w.result->report.success)
    return ReportError("register: run a successful registration before accepting it");
  if (path.empty()) return ReportError("register: give the project file to save");
  if (!w.session) return ReportError("register: nothing is being registered");
  if (w.saving) return;
  if (w.session->kind == WizardKind::kPlace) {
    // Placing changes the open project, which is saved where it is.
    if (path != s_.project_path)
      return ReportError("place: Accept saves the open project in place, not to " + path);
    return AcceptPlacement();
  }
  // The registered project replaces the open one when it opens.
  if (std::string why = UnsavedWork("register: accept"); !why.empty()) return ReportError(why);
  w.saving = true;
  s_.status = "saving " + path + " ...";
  auto result = w.result;
  auto session = w.session;
  // Registering the open project again: its measurements and region stay with it (the default
  // path is the open project's own file, which is overwritten).
  std::optional<std::vector<ProjectMeasurement>> measurements;
  std::optional<std::vector<std::string>> region;
  // The open project's other flights stay with it: the wizard registers the chosen flight's map.
  ProjectData flights;
  if (s_.db) {
    measurements = s_.measurements;
    region = RegionNames(s_.db->cad(), s_.region);
    flights.flight_id = s_.db->project().flight_id;
    flights.date = s_.db->project().date;
    flights.other_flights = s_.db->project().other_flights;
    RebaseInputPaths(flights, s_.project_path, path);
  } else if (session->kind == WizardKind::kProject) {
    // An unregistered project registered into its own file keeps what that file held.
    measurements = session->kept_measurements;
    region = session->kept_region;
  }
  // Over the open project's own file: refused, not merged, when another program (add-flight,
  // planes) saved it since this window read it, so that nothing it wrote is lost.
  std::optional<std::string> expected_revision;
  if (s_.db && path == s_.project_path) expected_revision = file_revision_;
  accept_job_.Start(
      "saving " + path,
      [result, session, path, measurements, region, flights,
       expected_revision]() -> Result<OpenedProject> {
        ProjectData project = result->project;
        project.flight_id = flights.flight_id;
        project.date = flights.date;
        project.other_flights = flights.other_flights;
        if (measurements) {
          // Measured under the old poses: measured again under the new ones before they are saved.
          project.measurements = *measurements;
          if (auto failed = RemeasureUnderNewRegistration(project, session->cad); !failed.ok())
            return failed.error();
        }
        if (region) project.region = *region;
        // Stored relative to where the project is saved, so that it survives being moved with them.
        project.site_dir = PortableInputPath(session->site_dir, path);
        project.cad_model = PortableInputPath(session->cad_model, path);
        project.images_dir = PortableInputPath(session->images_dir, path);
        project.map_source = PortableInputPath(session->map_source, path);
        project.cad_fingerprint = session->cad_fingerprint;
        if (Status saved =
                SaveProject(project, path,
                            {.expected_revision = expected_revision, .writer = "plumbline window"});
            !saved.ok())
          return saved.error();
        // What was saved is what opens: the file, read back, as File > Open reads it (the same
        // flight).
        return OpenProjectFile(path, std::to_string(project.flight_id));
      });
  w.out_path = path;
}

void Controller::WizardSaveClicks(const std::string& path) {
  WizardState& w = s_.wizard;
  if (!w.session) return ReportError("save clicks: nothing is being registered");
  if (w.cad_points.size() != 4 || w.pixels.size() != 4)
    return ReportError(
        "save clicks: click 4 corners on the model and the same 4 in the keyframe first");
  if (path.empty()) return ReportError("save clicks: give the file to write");
  const Keyframe& k = w.session->map.keyframes[w.keyframe_index];
  RegistrationClicks clicks;
  clicks.keyframe = k.id;
  clicks.image = k.image;
  for (int i = 0; i < 4; ++i)
    clicks.cad_points[i] = w.cad_points[i], clicks.pixels[i] = w.pixels[i];
  if (Status written = WriteClicksJson(clicks, path); !written.ok())
    return ReportError("save clicks: " + written.error().message);
  w.clicks_path = path;
  s_.status =
      "clicks saved to " + path + " (keyframe " + std::to_string(k.id) + ", " + k.image + ")";
}

void Controller::PollWizardJobs() {
  WizardState& w = s_.wizard;
  if (std::optional<Result<OpenedSite>> r = site_job_.Poll()) {
    w.opening = false;
    if (!r->ok()) return ReportError("register: " + r->error().message);
    // Measured or marked while the site loaded: the open project stays, with its work.
    if (std::string why = UnsavedWork("register"); !why.empty()) return ReportError(why);
    auto session = r->value().session;
    AdoptSession(session, std::move(r->value().mesh),
                 (std::filesystem::path(session->site_dir) / "registered.plumbline").string());
    s_.status = "site " + session->source + ": click 4 corners of an entity on the model";
  }
  if (std::optional<Result<WizardResult>> r = wizard_job_.Poll()) {
    const bool same_session = wizard_job_session_ == w.session;
    wizard_job_session_.reset();
    if (!same_session) return;  // registered what is no longer being registered
    w.running = false;
    const char* what = w.session->kind == WizardKind::kPlace ? "place: " : "register: ";
    if (!r->ok()) return ReportError(what + r->error().message);
    w.result = std::make_shared<const WizardResult>(std::move(r->value()));
    w.has_result = true;
    const RegistrationReport& rep = w.result->report;
    if (!rep.success) return ReportError(what + rep.message);
    s_.status = (w.result->is_placement
                     ? "placed " + std::to_string(w.result->placed_keyframes.size()) + " keyframes"
                     : "registered (" + rep.method + ")") +
                ": click residual RMS " + Fixed("%.2f", w.result->rms_px) +
                " px; check the edges on the keyframe, then Accept";
  }
  if (std::optional<Result<OpenedProject>> r = accept_job_.Poll()) {
    w.saving = false;
    const bool placing = w.session && w.session->kind == WizardKind::kPlace;
    if (!r->ok())
      return ReportError((placing ? "place: saving " : "register: saving ") + w.out_path + ": " +
                         r->error().message);
    // Measured or marked while it saved: the registered project is on disk, the open one stays.
    if (std::string why = UnsavedWork("register: saved " + r->value().path + ", not opened");
        !why.empty())
      return ReportError(why);
    const WizardState done = w;
    Adopt(std::move(r->value()));
    s_.wizard = done;  // the result stays on show until the engineer moves on
    s_.wizard.session.reset();
    s_.wizard.running = false;
    s_.mode = Mode::kInspect;
    s_.status = done.result && done.result->is_placement
                    ? "placed " + std::to_string(done.result->placed_keyframes.size()) +
                          " keyframes: " + s_.project_path + " saved and opened again"
                    : "registered project saved to " + s_.project_path + " and opened";
  }
}

}  // namespace plumbline::app
