// The Controller's background work: opening a project, loading images, detecting windows,
// saving; and how each result lands in the AppState (PollJobs, on the UI thread).
#include <chrono>
#include <cstdio>

#include "controller.hpp"

namespace plumbline::app {

void Controller::OpenProject(const std::string& path, const std::string& flight) {
  if (path.empty()) return ReportError("open: no project path given");
  // Opening replaces the open project: its unsaved work would be lost.
  if (std::string why = UnsavedWork("open " + path); !why.empty()) return ReportError(why);
  // The last thing asked for is what opens: a site still loading is dropped.
  if (site_job_.busy()) {
    site_job_.Cancel();
    s_.wizard.opening = false;
  }
  // An explicit open wins over a flight switch on its way.
  switch_job_.Cancel();
  s_.flights.switching = false;
  keep_view_on_open_ = false;
  reselect_.clear();
  s_.opening = true;
  s_.status = "opening " + path + " ...";
  open_job_.Start("opening " + path, [path, flight] { return OpenAnyProjectFile(path, flight); });
}

std::string Controller::UnsavedWork(const std::string& what) const {
  if (!s_.db) return {};
  const bool m = s_.measurements_unsaved, r = s_.region.unsaved();
  if (!m && !r) return {};
  return what + ": the open project has unsaved " +
         (m && r ? "measurements and region"
          : m    ? "measurements"
                 : "region") +
         "; save them first (Ctrl+S)";
}

void Controller::CancelProjectJobs() {
  image_job_.Cancel();
  windows_job_.Cancel();
  thumbnail_job_.Cancel();
  CancelTexturing();
  wizard_job_.Cancel();
  wizard_job_session_.reset();
  image_to_upload_.reset();
  thumbnails_to_upload_.clear();
  textured_to_upload_.reset();
  ResetFindings();
}

void Controller::Adopt(OpenedProject opened) {
  // Results still on their way are the previous project's (or site's): none may land on this one.
  CancelProjectJobs();
  s_.db = std::move(opened.db);
  ++s_.db_generation;
  s_.project_path = opened.path;
  s_.open_path_input = opened.path;
  s_.keyframe_index_by_id.clear();
  const std::vector<Keyframe>& keyframes = s_.db->project().map.keyframes;
  for (std::size_t i = 0; i < keyframes.size(); ++i)
    s_.keyframe_index_by_id[keyframes[i].id] = static_cast<int>(i);
  ClearSelection();
  s_.shown = ShownKeyframe{};
  s_.pending = PendingMeasurement{};
  // A project opened while the wizard had a site: the site is no longer what is shown.
  s_.wizard.session.reset();
  s_.wizard.running = false;  // its run was cancelled above
  if (s_.mode == Mode::kRegister) s_.mode = Mode::kInspect;
  s_.measurements = s_.db->project().measurements;
  s_.measurements_unsaved = false;
  file_revision_ = s_.db->project().revision;
  file_measurements_ = s_.db->project().measurements;
  file_region_ = s_.db->project().region;
  ++revision_;
  model_edges_ = opened.mesh.edge_positions;
  mesh_to_upload_ = std::move(opened.mesh);
  AdoptRegion();
  StartStoreys();
  AdoptFlights();
  // Another flight of the same project: the engineer keeps looking where they were, at the window
  // they had selected.
  if (std::exchange(keep_view_on_open_, false)) {
    if (!reselect_.empty()) {
      if (QueryResult q = QueryElement(*s_.db, reselect_); q.ok) Select(std::move(q));
    }
  } else {
    FitView();
  }
  reselect_.clear();
  char text[160];
  std::snprintf(text, sizeof(text), "opened in %.2f s: %zu elements, %zu keyframes, %zu points",
                opened.seconds, s_.db->cad().elements.size(), keyframes.size(),
                s_.db->project().point_in_cad.size());
  s_.status = text;
  RememberRecent(opened.path);
}

void Controller::PollJobs() {
  PollWizardJobs();
  if (std::optional<Result<ProjectOpening>> r = open_job_.Poll()) {
    s_.opening = false;
    if (!r->ok()) {
      ReportError("open: " + r->error().message);
    } else {
      AdoptOpening(std::move(r->value()));
      if (!merge_note_.empty()) s_.status = merge_note_;  // why it opened again
    }
    merge_note_.clear();
  }
  if (std::optional<Result<KeyframeImage>> r = image_job_.Poll()) {
    s_.shown.loading = false;
    if (r->ok()) {
      KeyframeImage& image = r->value();
      s_.shown.loaded = true;  // the App uploads the texture before this frame draws
      s_.shown.width = image.rgba.width;
      s_.shown.height = image.rgba.height;
      shown_gray_ = std::move(image.gray);
      image_to_upload_ = std::move(image.rgba);
      if (s_.layers.windows) StartWindowDetection();
    } else {
      s_.shown.error = r->error().message;
      ReportError("image: " + r->error().message);
    }
  }
  if (std::optional<Result<ThumbnailImages>> r = thumbnail_job_.Poll()) {
    if (r->ok()) {
      ThumbnailImages& t = r->value();
      for (std::size_t i = 0; i < t.images.size() && i < s_.thumbnails.size(); ++i) {
        if (t.images[i]) {
          s_.thumbnails[i].ready = true;
          s_.thumbnails[i].width = t.images[i]->width;
          s_.thumbnails[i].height = t.images[i]->height;
          thumbnails_to_upload_.emplace_back(static_cast<int>(i), std::move(*t.images[i]));
        } else {
          s_.thumbnails[i].error = t.errors[i];
        }
      }
    }
  }
  if (std::optional<Result<std::vector<DetectedWindow>>> r = windows_job_.Poll()) {
    s_.shown.windows_running = false;
    s_.shown.windows_done = true;
    if (r->ok()) {
      s_.shown.windows = std::move(r->value());
      s_.status = "detected " + std::to_string(s_.shown.windows.size()) + " windows";
    } else {
      ReportError("window detection: " + r->error().message);
    }
  }
  if (std::optional<Result<SaveOutcome>> r = save_job_.Poll()) {
    s_.saving = false;
    if (r->ok() && saving_generation_ != s_.db_generation) {
      s_.status = "saved the project that was open before";  // nothing of this one is saved
    } else if (r->ok()) {
      AdoptSave(std::move(r->value()));
    } else {
      ReportError("save: " + r->error().message);
    }
  }
  PollTexturing();
  PollProjectJobs();
  PollFindings();
  PollFlights();
}

void Controller::AdoptSave(SaveOutcome saved) {
  if (revision_ == saving_revision_) s_.measurements_unsaved = false;
  s_.region.MarkSaved(saving_region_revision_);
  if (saved.merges == 0) {
    if (s_.flights.file_path == s_.project_path) FlightsFileSaved(saved.revision);
    file_revision_ = std::move(saved.revision);
    file_measurements_ = std::move(saved.measurements);
    file_region_ = std::move(saved.region);
    s_.status = "saved " + s_.project_path;
    return;
  }
  // The file now holds another writer's changes too, which this window does not show: it keeps
  // the old revision (a later save merges again, never overwrites) and opens the file again when
  // nothing is left unsaved.
  s_.status = "saved " + s_.project_path +
              ": another program had saved it since it was opened; your edits were added to its "
              "version";
  if (!UnsavedWork("reopen").empty()) return;
  merge_note_ = s_.status + ", opened again";
  OpenProject(s_.project_path, ChosenFlight());
}

bool Controller::Idle() const {
  return !open_job_.busy() && !image_job_.busy() && !thumbnail_job_.busy() &&
         !windows_job_.busy() && !save_job_.busy() && !site_job_.busy() && !wizard_job_.busy() &&
         !accept_job_.busy() && !create_job_.busy() && !relink_job_.busy() && !mesh_to_upload_ &&
         !image_to_upload_ && thumbnails_to_upload_.empty() && !texture_job_.busy() &&
         !textured_to_upload_ && FindingsIdle() && FlightsIdle();
}

std::vector<std::string> Controller::BusyLabels() const {
  std::vector<std::string> out;
  auto add = [&out](const auto& job) {
    if (!job.busy()) return;
    char text[48];
    std::snprintf(text, sizeof(text), " %.1f s", job.seconds());
    out.push_back(job.label() + text);
  };
  add(open_job_);
  add(image_job_);
  add(thumbnail_job_);
  add(windows_job_);
  add(save_job_);
  add(site_job_);
  add(wizard_job_);
  add(accept_job_);
  add(relink_job_);  // the create job has its own progress bar (DrawProjectStatus)
  add(bcf_job_);     // Inspect all and the exports have theirs (DrawInspectStatus)
  add(storeys_job_);
  add(flight_dbs_job_);
  add(switch_job_);  // the window states have their progress bar (the Flights section)
  return out;
}

std::optional<ModelMesh> Controller::TakeModelMesh() {
  std::optional<ModelMesh> out = std::move(mesh_to_upload_);
  mesh_to_upload_.reset();
  return out;
}

std::optional<RgbaImage> Controller::TakeShownImage() {
  std::optional<RgbaImage> out = std::move(image_to_upload_);
  image_to_upload_.reset();
  return out;
}

std::string Controller::ChosenFlight() const {
  return s_.db ? std::to_string(s_.db->project().flight_id) : "";
}

std::vector<std::pair<int, RgbaImage>> Controller::TakeThumbnails() {
  return std::exchange(thumbnails_to_upload_, {});
}

}  // namespace plumbline::app
