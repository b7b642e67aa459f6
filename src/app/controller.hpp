// What the engineer can do, as actions on the AppState: open a project, query the model, show a
// keyframe, measure, save. Panels, the 3D-view input handler and the script player call these;
// none of them changes the state directly (no logic in UI callbacks, shared/STYLE.md). Anything
// slow runs as a Job and lands in the state in PollJobs, once per frame.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app_state.hpp"
#include "image_loader.hpp"
#include "jobs.hpp"
#include "model_mesh.hpp"
#include "plumbline/report/report.hpp"
#include "project_opening.hpp"
#include "texture_job.hpp"

namespace plumbline::app {

struct ThumbnailImages {
  std::vector<std::optional<RgbaImage>> images;  // per ranked view; nullopt: see errors
  std::vector<std::string> errors;
};

class Controller {
 public:
  explicit Controller(AppState& state) : s_(state) {}

  // File > Open. The current project stays open until the new one has loaded; on failure it
  // stays, and the error goes to the banner. A registered project opens for inspection, an
  // unregistered one in the registration wizard, one whose inputs moved in the Locate prompt
  // (project_opening.hpp).
  // `flight`: which of its flights (SelectFlight's selector; "" the latest).
  void OpenProject(const std::string& path, const std::string& flight = "");
  void PollJobs();
  // No background work running and nothing waiting for the painters.
  bool Idle() const;
  // "opening project 2.1 s", ... for the status bar.
  std::vector<std::string> BusyLabels() const;

  // Click-to-query (paper section 5.4): the pick ray through a screen point of the 3D view.
  void QueryAtScreen(double screen_x, double screen_y);
  // Element search: exact name or IFC GlobalId.
  void QueryByName(const std::string& name_or_guid);
  void ClearSelection();
  // Points the 3D view at an element's outward face; false when there is no such element.
  bool FocusOnElement(const std::string& name_or_guid);
  void FitView();

  void ShowKeyframe(int keyframe_index);
  // A click on the image panel at an image pixel (distorted pixels): in Mode::kMeasure the first
  // or second point of a measurement (paper section 5.5).
  void ClickImage(const Eigen::Vector2d& pixel);
  void CancelPendingMeasurement();
  void DeleteMeasurement(std::size_t index);
  void SetWindowsOverlay(bool on);
  // The mode buttons: what a click means from now on; a measurement's pending first point is
  // dropped.
  void SetMode(Mode mode);
  // A layer's checkbox (a member of Layers); the windows layer through SetWindowsOverlay.
  void SetLayer(bool Layers::*layer, bool on);
  // Ctrl+S: the project with the measurements, all or nothing (SaveProject).
  void Save();

  // The registration wizard (paper section 5.1; controller_register.cpp). OpenSite loads a site
  // folder to register (the open project is closed; refused while it has unsaved measurements);
  // RegisterOpenProject registers the open project's map again.
  void OpenSite(const std::string& site_dir);
  void RegisterOpenProject();
  void WizardClickModel(double screen_x, double screen_y);  // a corner on the model, snapped
  void WizardClickImage(const Eigen::Vector2d& pixel);      // the same corner in the keyframe
  void WizardUndo();                                        // the last click
  void WizardReset();                                       // every click and the result
  void WizardRun();
  // Saves the registered project to `project_path` (all or nothing) and opens it.
  void WizardAccept(const std::string& project_path);

  // The clicks as a clicks file (WriteClicksJson: the keyframe by id and image name), so that
  // `plumbline register PROJECT --clicks FILE` does the same registration. Needs 4 + 4 clicks.
  void WizardSaveClicks(const std::string& path);

  // Place excluded keyframes... (issue 12; wizard_place.hpp, controller_place.cpp): the wizard in
  // its place mode on the open project, on its first excluded keyframe. Run is then PlaceByClicks
  // on a Job, Accept saves the placed project in place (one SaveProject) and opens it again.
  void PlaceExcludedKeyframes();
  // The keyframe the image corners are clicked in (the place mode's chooser). Another keyframe
  // drops the image corners clicked so far and the last result; the model corners stay.
  void WizardChooseKeyframe(int keyframe_index);
  // Leaves the wizard on the open project (registering it again, placing): nothing is saved, a
  // run still going is dropped, back to Inspect.
  void WizardCancel();

  // File > New project, Locate..., the folder browser, recent projects (issue 12 item 3;
  // controller_project.cpp).
  void ShowNewProject();
  void CloseNewProject();
  // The window's Create: CreateNewProject off the UI thread, progress in the status bar, then the
  // registration wizard on the new project. Refused over unsaved work.
  void CreateProject();
  void CancelCreateProject();  // stops COLMAP at its next poll; nothing is written
  void LoadRecentProjects();   // at start, from RecentProjectsFile()
  void OpenRecent(std::size_t index);
  // The browser of a field (its "..." button), starting at `start` (the field's value).
  void Browse(BrowseField field, const std::string& start);
  void BrowserClick(const std::string& name);
  void BrowserDoubleClick(const std::string& name);
  void BrowserChoose();  // the picked path goes into the field, or to Relink for a Locate field
  void CloseBrowser();
  // Locate...: `input` ("model" or "images") of the project in the Locate prompt is at `path`;
  // checked by RelinkProject (a wrong one: the banner says why, nothing changes), saved, opened.
  void Relink(const std::string& input, const std::string& path);
  void CloseLocate();

  // The inspection region (paper Figure 2a; controller_region.cpp). Element indices into
  // CadModel::elements; the view's Shift+click and Shift+drag and the Region panel call these.
  void ToggleRegionElement(int element);
  // Adds (or with `remove` takes out) every element whose outward face centre projects inside
  // the screen box (region_select.hpp).
  void SelectRegionBox(const ScreenRect& box, bool remove);
  void ClearRegion();
  // "Texture region": TextureRegion on a Job over the region's elements (empty: every facade
  // plane), progress in state.texturing; the model goes to the fly-through when it is done.
  void StartTexturing();
  // Stops a texturing run at its next plane (its worker then frees the cores); no model results.
  void CancelTexturing();
  // T: the 3D view flies through the textured model; again (or Esc) back to the orbit camera,
  // which flying leaves untouched (controller_fly.cpp).
  void ToggleFlyThrough();
  void EnterFlyThrough();
  void LeaveFlyThrough();

  // Findings (issue 14 item 4; controller_inspect.cpp). InspectAll: InspectWindows on a Job with
  // the Inspection section's tolerance, progress in state.inspect; then the windows are coloured
  // by deviation. ExportBcf / ExportReport: WriteReport of the last Inspect all (the BCF alone;
  // index.html and windows.csv) on a Job, into <project>-report beside the project.
  void InspectAll();
  void SetInspectOptions(double tolerance_m, bool bcf_every_measured);
  void ExportBcf();
  void ExportReport();

  // BCF read back (issue 14 item 2; controller_bcf.cpp). OpenFile is File > Open... and a file
  // dropped on the window: a .bcfzip or BCF folder opens as BCF, anything else as a project.
  // OpenBcf reads it on a Job; its topics are listed (state.bcf), the open project stays.
  // ChooseBcfTopic selects the element of its viewpoint's first IfcGuid (as a click does: the
  // ranked photos) and puts the 3D view at the viewpoint's camera (BCF -> CAD frame).
  void OpenFile(const std::string& path);
  void OpenBcf(const std::string& path);
  void ChooseBcfTopic(int index);
  void CloseBcf();

  // The element browser (issue 14 item 4; controller_bcf.cpp): the search (any part of a name or
  // GlobalId, as typed), the filter, and a choice, which selects the element as a click does and
  // points the view at it.
  void SetElementSearch(std::string text);
  void SetElementFilter(ElementFilter filter);
  void ChooseElement(int element);

  // Flights over time (issue 17 item 5; controller_flights.cpp). ChooseFlight shows another flight
  // of the open project (a number, a date or "latest"): its map, views and measurements; the view
  // and the selected element stay. Refused over unsaved work. ComputeWindowStates: every flight's
  // window states on a Job (StatesOfEveryFlight, as `plumbline history`), then the model is
  // coloured by the chosen flight's and its changes are listed. ChooseChange selects a listed
  // change's window and shows its best photo.
  void ChooseFlight(const std::string& selector);
  void ComputeWindowStates();
  void ChooseChange(std::size_t index);

  // The new project window's fields, as typed before Create (controller_project.cpp).
  void SetNewProjectForm(NewProjectForm form);
  // The Region panel's texel size (metres) and method, used by the next StartTexturing.
  void SetTexturingOptions(double texel_size_m, bool paper_method);
  // The fly-through's fixed time step per frame (0: the measured frame time), its speed, and its
  // eye (CAD frame, metres) and direction (FlyCamera::SetPose, radians; controller_fly.cpp).
  void SetFlyTimeStep(double seconds);
  void SetFlySpeed(double m_per_s);
  void SetFlyPose(const glm::dvec3& eye_in_cad, double yaw_rad, double pitch_rad);

  // The text fields (File > Open's path, the element search, the wizard's site folder) as typed
  // before their button is pressed.
  void SetOpenPathInput(std::string path) { s_.open_path_input = std::move(path); }
  void SetSearchInput(std::string text) { s_.search_input = std::move(text); }
  void SetSiteInput(std::string site_dir) { s_.wizard.site_input = std::move(site_dir); }
  // The frame-time statistics start again (the status bar's, and the state dump's).
  void ResetFrameTimes() { s_.frames.Reset(); }

  void ReportError(std::string message);
  void SetStatus(std::string message) { s_.status = std::move(message); }

  // For the painters, once each after the job finished.
  std::optional<ModelMesh> TakeModelMesh();
  std::optional<RgbaImage> TakeShownImage();
  std::vector<std::pair<int, RgbaImage>> TakeThumbnails();  // (slot in state.thumbnails, image)
  std::shared_ptr<const TexturedModel> TakeTexturedModel();
  std::vector<std::pair<int, RgbaImage>> TakeFlightThumbnails();  // (slot in then_and_now, image)

 private:
  void Select(QueryResult result);
  void StartWindowDetection();
  void Adopt(OpenedProject opened);
  // The opened project's saved region, and no textured model yet (controller_region.cpp).
  void AdoptRegion();
  void PollTexturing();
  void PollWizardJobs();
  // The place mode's Accept: the placed project saved over the open one's file, then opened.
  void AcceptPlacement();
  void PollProjectJobs();
  // An opened project file of any kind (open, create, relink).
  void AdoptOpening(ProjectOpening opening);
  // The wizard on `session`: the open project closes, Register mode (site, unregistered project).
  void AdoptSession(std::shared_ptr<const WizardSession> session, ModelMesh mesh,
                    std::string out_path);
  void RememberRecent(const std::string& path);
  // Findings (controller_inspect.cpp, controller_bcf.cpp): a project opened or closed drops the
  // last inspection and the chosen topic, and reads its storeys for the element browser.
  void ResetFindings();
  void PollFindings();
  bool FindingsIdle() const;
  void StartExport(bool bcf);
  void AdoptInspection(InspectionReport report);
  void PollBcf();
  void PollStoreys();
  void StartStoreys();
  // Flights (controller_flights.cpp): a project adopted keeps what was computed for its file when
  // it is another flight of the same revision, else starts again; the view of the chosen flight.
  void AdoptFlights();
  void ResetFlights();
  void StartFlightDbs();
  // After this window saved the file (no merge): the flights are read again at `revision`.
  void FlightsFileSaved(const std::string& revision);
  void RefreshFlightView();
  void StartThenAndNow();
  void PollFlights();
  bool FlightsIdle() const;
  // The chosen flight as a selector, for the reopens after a save, a placement, a registration.
  std::string ChosenFlight() const;
  void RefreshElementGroups();
  std::filesystem::path ImagePathOf(
      int keyframe_index) const;  // the open project's or the wizard's
  int KeyframeCount() const;

  AppState& s_;
  Job<ProjectOpening> open_job_;
  Job<KeyframeImage> image_job_;
  Job<ThumbnailImages> thumbnail_job_;
  Job<std::vector<DetectedWindow>> windows_job_;
  struct SaveOutcome {
    std::string revision;
    int merges = 0;  // > 0: another program had saved the file; the edits went onto its version
    std::vector<ProjectMeasurement> measurements;  // what this window saved
    std::vector<std::string> region;
  };
  Job<SaveOutcome> save_job_;
  // The open file as this window last read or wrote it: its revision and the measurements and
  // region it then held, the base from which a save tells this window's edits from another
  // writer's (MergeWorkstationEdits).
  std::string file_revision_;
  std::vector<ProjectMeasurement> file_measurements_;
  std::vector<std::string> file_region_;
  Job<TexturingResult> texture_job_;
  std::shared_ptr<TextureProgress> texture_progress_;  // written by the job, read per frame
  std::shared_ptr<const TexturedModel> textured_to_upload_;
  std::uint64_t saving_region_revision_ = 0;
  int saving_generation_ = 0;  // the db_generation the running save was started for
  void AdoptSave(SaveOutcome saved);
  std::string merge_note_;  // the status to show once the project opened again after a merge
  // Work that belongs to the shown project or site: dropped when another one is adopted.
  void CancelProjectJobs();
  // Unsaved measurements or region: the message why `what` is refused (nothing is lost); empty if
  // none.
  std::string UnsavedWork(const std::string& what) const;
  struct OpenedSite {
    std::shared_ptr<const WizardSession> session;
    ModelMesh mesh;
  };
  Job<OpenedSite> site_job_;
  Job<WizardResult> wizard_job_;
  std::shared_ptr<const WizardSession>
      wizard_job_session_;  // what the running registration registers
  Job<OpenedProject> accept_job_;
  Job<CreatedProject> create_job_;
  std::shared_ptr<JobProgress> create_progress_;
  Job<ProjectOpening> relink_job_;
  Job<InspectionReport> inspect_job_;
  std::shared_ptr<JobProgress> inspect_progress_;
  Job<ReportResult> export_job_;
  std::shared_ptr<JobProgress> export_progress_;
  Job<BcfArchive> bcf_job_;
  struct Storeys {
    ElementStoreys storeys;
    std::string note;
  };
  Job<Storeys> storeys_job_;
  Job<std::vector<std::shared_ptr<const SpatialDatabase>>> flight_dbs_job_;
  Job<std::vector<FlightWindowStates>> states_job_;
  std::shared_ptr<JobProgress> states_progress_;
  Job<OpenedProject> switch_job_;
  Job<ThumbnailImages> flight_thumbnail_job_;
  std::vector<std::pair<int, RgbaImage>> flight_thumbnails_to_upload_;
  // A flight switch: the next Adopt keeps the view and selects this element again.
  bool keep_view_on_open_ = false;
  std::string reselect_;
  // The shown model's edges (CAD frame), kept from its mesh for the wizard's reprojection check.
  std::vector<float> model_edges_;
  // Bumps on every change to the measurements; a save that finishes with the revision it started
  // from leaves nothing unsaved.
  std::uint64_t revision_ = 0, saving_revision_ = 0;

  GrayImage shown_gray_;  // the shown keyframe, for window detection and corner snap
  std::optional<ModelMesh> mesh_to_upload_;
  std::optional<RgbaImage> image_to_upload_;
  std::vector<std::pair<int, RgbaImage>> thumbnails_to_upload_;
};

}  // namespace plumbline::app
