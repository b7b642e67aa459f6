// The registration wizard's place mode (issue 12, "the same in the window"; wizard_place.hpp):
// the open project's excluded keyframes, placed by clicks of their own. Clicks, Undo, Reset and
// Save clicks are the registration's (controller_register.cpp); Run and Accept branch here.
#include <filesystem>

#include "controller.hpp"
#include "wizard_place.hpp"

namespace plumbline::app {
namespace {

// Beside the project, apart from the registration's own clicks file (DefaultClicksPath), so that
// saving the place clicks never overwrites those: P.plumbline -> P.place.clicks.json.
std::string PlaceClicksPath(const std::string& project_path) {
  const std::filesystem::path p(project_path);
  return (p.parent_path() / (p.stem().string() + ".place.clicks.json")).string();
}

std::string KeyframeName(const Keyframe& k) {
  return k.image + " (keyframe " + std::to_string(k.id) + ")";
}

}  // namespace

void Controller::PlaceExcludedKeyframes() {
  if (!s_.db) return ReportError("place: no project is open");
  if (s_.wizard.saving) return ReportError("place: the project is still being saved");
  Result<std::shared_ptr<const WizardSession>> session =
      SessionForPlacing(s_.db->project(), s_.db->cad(), s_.project_path);
  if (!session.ok()) return ReportError("place: " + session.error().message);
  // The clicks are on the CAD model, not the textured one.
  LeaveFlyThrough();
  wizard_job_.Cancel();  // a run for what was registered before
  wizard_job_session_.reset();
  const std::string site_input = s_.wizard.site_input;
  s_.wizard = WizardState{};
  s_.wizard.site_input = site_input;
  s_.wizard.session = std::move(*session);
  s_.wizard.out_path = s_.project_path;  // placing saves in place
  s_.wizard.clicks_path = PlaceClicksPath(s_.project_path);
  s_.wizard.keyframe_index = s_.wizard.session->excluded_keyframes.front();
  s_.mode = Mode::kRegister;
  ShowKeyframe(s_.wizard.keyframe_index);
  s_.status =
      "place " + std::to_string(s_.wizard.session->excluded_keyframes.size()) +
      " excluded keyframes: click 4 corners of an entity on the model, the same 4 in one of them";
}

void Controller::WizardChooseKeyframe(int k) {
  WizardState& w = s_.wizard;
  if (!w.session) return ReportError("wizard: nothing is being registered");
  if (w.running) {
    s_.status = "wait for the run to finish";
    return;
  }
  if (k < 0 || k >= static_cast<int>(w.session->map.keyframes.size()))
    return ReportError("wizard: the map has no keyframe index " + std::to_string(k));
  if (k != w.keyframe_index) {
    // The image corners were clicked in the other keyframe; the result was for them.
    w.pixels.clear();
    w.has_result = false;
    w.result.reset();
  }
  w.keyframe_index = k;
  ShowKeyframe(k);
  s_.status = "click the 4 corners in " + KeyframeName(w.session->map.keyframes[k]);
}

void Controller::WizardCancel() {
  WizardState& w = s_.wizard;
  if (!w.session) return;
  if (!s_.db) return ReportError("wizard: cancel returns to an open project; open one instead");
  if (w.saving) return ReportError("wizard: the project is being saved");
  const bool placing = w.session->kind == WizardKind::kPlace;
  wizard_job_.Cancel();  // its result is dropped
  wizard_job_session_.reset();
  const std::string site_input = w.site_input;
  w = WizardState{};
  w.site_input = site_input;
  s_.mode = Mode::kInspect;
  s_.status = std::string(placing ? "placing" : "registration") + " cancelled: " + s_.project_path +
              " is unchanged";
}

void Controller::AcceptPlacement() {
  WizardState& w = s_.wizard;
  if (!s_.db) return ReportError("place: no project is open");
  if (s_.saving)
    return ReportError("place: the project is being saved (Ctrl+S); accept again when it is done");
  // The project opens again from the file when it is saved: unsaved work is saved first.
  if (std::string why = UnsavedWork("place: accept"); !why.empty()) return ReportError(why);
  w.saving = true;
  const std::string path = s_.project_path;
  s_.status = "saving " + path + " ...";
  auto result = w.result;
  auto session = w.session;
  const std::string stored_images = s_.db->project().images_dir;
  const std::vector<ProjectMeasurement> measurements = s_.measurements;
  const std::vector<std::string> region = RegionNames(s_.db->cad(), s_.region);
  accept_job_.Start(
      "saving " + path,
      [result, session, path, stored_images, measurements, region, revision = file_revision_,
       flight = ChosenFlight()]() -> Result<OpenedProject> {
        ProjectData project = result->project;
        project.measurements = measurements;
        // The planes may have been fitted again with the placed points: measured again on them (the
        // images folder is still absolute here, as the measuring needs it).
        if (auto failed = RemeasureUnderNewRegistration(project, session->cad); !failed.ok())
          return failed.error();
        project.region = region;
        project.images_dir = stored_images;  // as the file had it (maybe relative to it)
        // Refused, not merged, when another program saved the file meanwhile: placing again on
        // its version is the engineer's decision.
        if (Status saved = SaveProject(
                project, path, {.expected_revision = revision, .writer = "plumbline window"});
            !saved.ok())
          return saved.error();
        // What was saved is what opens (the same flight): queries then use the placed keyframes.
        return OpenProjectFile(path, flight);
      });
}

}  // namespace plumbline::app
