// The project file: the aligned spatial database and everything the engineer keeps, in SQLite
// (schema in docs/project-format.md). SQLite stays inside src/project/.
//
// Every save writes the complete project into a fresh SQLite file beside the target, in one
// transaction, and renames it over the target only after COMMIT: a failed or interrupted save
// leaves the previous project byte-identical, and a new path only ever holds a complete project
// (docs/project-format.md, "Atomic saves").
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// The schema this build writes, and the oldest it still reads. Version 2 added the planes and the
// point-plane assignment; version 3 the engineer's measurements (the workstation's list, paper
// section 5.5); version 4 the inspection region (paper Figure 2a); version 5 the keyframe checks
// against the model (issue 12); version 6 the registration's uncertainty and keyframes as typed
// columns (issue 13; older files: read once from their report_json); version 7 several flights
// (issue 17: the flights table and a flight column on every table of a flight's data; an older
// file loads as one undated flight, id 1). Older files load with what they lack empty, and saving
// one writes version 7.
// Files outside [kOldestReadableProjectSchema, kProjectSchemaVersion] are refused with a message
// saying which.
inline constexpr int kProjectSchemaVersion = 7;
inline constexpr int kOldestReadableProjectSchema = 1;

// A plane fitted to the aligned map (paper section 5.3), CAD frame: normal . x + offset = 0, with
// |normal| = 1 and offset in metres.
struct ProjectPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  Eigen::AlignedBox3d bounds;  // of its inliers
  double rms_m = 0;
  int inlier_count = 0;
};

// A distance the engineer measured on a keyframe from two clicks (paper section 5.5), as the
// workstation keeps it. Pixels are distorted image pixels (OpenCV convention); metres.
struct ProjectMeasurement {
  std::int64_t id = 0;           // unique in the project
  std::int64_t keyframe_id = 0;  // a Keyframe::id of the map
  Eigen::Vector2d from_px = Eigen::Vector2d::Zero(), to_px = Eigen::Vector2d::Zero();
  double distance_m = 0, sigma_m = 0;  // one sigma
  std::string method;                  // "plane" or "paper" (metric/measure.hpp)
  std::string element;                 // the CAD element whose plane was used; may be empty
  std::string created;  // when it was measured, ISO 8601 UTC ("2024-05-01T12:00:00Z")
};

// A keyframe of the registered map checked against the model (metric/keyframe_check.hpp): does
// what it shows agree with the CAD model seen through its pose? An excluded keyframe is left out
// of queries, inspection and texturing; the others are used. A relocalised keyframe's
// keyframe_cam_from_cad (and its own points' point_in_cad) were corrected against the model and no
// longer follow registration.cad_from_map (metric/keyframe_relocalise.hpp).
struct KeyframeCheck {
  std::int64_t keyframe_id = 0;
  std::string state;  // "agrees", "undecided" (too little to tell), "excluded" or "relocalised"
  int windows_expected = 0;  // CAD windows its pose shows whole
  int windows_agreeing = 0;  // of those, a detected window lies on the projected outline
  int points = 0;            // map points it observes
  int points_on_model = 0;   // of those, within the check's distance of a CAD surface
  std::string reason;        // for the engineer
};

// The registration result kept in the project.
struct RegistrationRecord {
  std::string method;  // "paper" or "refined"
  Sim3d cad_from_map;
  // The refinement's one-sigma uncertainties of cad_from_map (0: not estimated, as after the
  // paper method); the plane measurement propagates them (metric/measure.hpp).
  double scale_sigma_rel = 0, rotation_sigma_deg = 0, translation_sigma_m = 0;
  // The clicked keyframe and its NCC partner (map ids); -1: not known.
  std::int64_t keyframe0 = -1, keyframe1 = -1;
  // The full `plumbline register` report as it printed it, for the engineer; written from the
  // report, never read back by the algorithms.
  std::string report_json;
};

// One flight over the building (issue 17): its images and map, its registration to the model and
// what was derived from it. A project holds one or more; ProjectData is the chosen flight plus the
// others, so that every query, measurement, inspection and texture is of one flight.
struct ProjectFlight {
  // Unique in the project, from 1 in the order the flights were added; the flights table's key.
  std::int64_t flight_id = 1;
  // The day it was flown, YYYY-MM-DD (IsFlightDate); empty for a flight of a file written before
  // flights (schema version 6 and older), which has no date until one is given.
  std::string date;
  // Inputs, as paths (absolute, or relative to the project file's folder: project_paths.hpp).
  std::string images_dir;
  // Where the map was read from (a COLMAP folder, a .msg, a .json), as the paths above; may be
  // empty (older files).
  std::string map_source;
  // The SLAM map as read (map frame).
  SlamMap map;
  // The aligned spatial database: the registration and, derived from it, every keyframe pose
  // and map point in the CAD frame (index-aligned with map.keyframes / map.points).
  bool registered = false;
  RegistrationRecord registration;
  std::vector<Rigid3d> keyframe_cam_from_cad;
  std::vector<Eigen::Vector3d> point_in_cad;
  // Planes fitted to point_in_cad (empty until `plumbline planes` runs) and, index-aligned with
  // map.points, each point's plane (index into planes) or -1 for an outlier; empty with no planes.
  // Both only when registered; point_plane is empty or one per point (a fit that found no plane
  // leaves it all -1, kept as such), and each plane's inlier_count equals the number of points
  // assigned to it. SaveProject and LoadProject refuse anything else.
  std::vector<ProjectPlane> planes;
  std::vector<int> point_plane;
  // The engineer's measurements on this flight's keyframes, in the order they were taken (empty
  // before version 3).
  std::vector<ProjectMeasurement> measurements;
  // The registered keyframes checked against the model, one per keyframe in map order, or empty
  // (not checked: older files, or a registration that ran no check). Only when registered.
  std::vector<KeyframeCheck> keyframe_checks;
};

// The project: what belongs to all its flights, the chosen flight (the ProjectFlight base: every
// algorithm reads project.map, project.registration, ... of it) and the other flights.
struct ProjectData : ProjectFlight {
  // The file's schema version after LoadProject; SaveProject always writes kProjectSchemaVersion.
  int schema_version = kProjectSchemaVersion;
  // What identifies the file's content as LoadProject read it: every save writes a new random
  // revision (meta.revision), so a writer can tell whether someone else saved since it loaded
  // (ProjectSaveOptions::expected_revision). Empty for a new project and for files written
  // before issue 15. Not part of the content: two saves of the same data differ only in it.
  std::string revision;
  // Inputs, as paths (absolute, or relative to the project file's folder: project_paths.hpp).
  std::string site_dir;  // the synthetic site it came from; empty for a project made from files
  std::string cad_model;
  // What identifies the CAD model (inputs/project_inputs.hpp, CadFingerprint): element count and a
  // digest of the element names, so that relinking a moved model can check it is the same one.
  // Empty in older files.
  std::string cad_fingerprint;
  // The inspection region the engineer marked on the model (paper Figure 2a): CAD element names
  // (CadElement::name), each once, in the order they were added. It drives texturing (`plumbline
  // texture` without --region, the workstation's Texture region); empty = none marked, texturing
  // takes every facade plane. Empty before version 4. Names are not checked against the model here
  // (the project does not load it); an entry the model lacks is the texturing's error.
  std::vector<std::string> region;
  // The project's other flights, by flight_id; empty for a project of one flight.
  std::vector<ProjectFlight> other_flights;
};

// True for a calendar date written YYYY-MM-DD (month 1-12, the day within the month).
bool IsFlightDate(const std::string& date);

// Every flight's id and date, by date (undated first), then by id: the order `info` lists them.
struct FlightSummary {
  std::int64_t flight_id = 0;
  std::string date;
  int keyframes = 0;
  bool registered = false;
};
std::vector<FlightSummary> ListFlights(const ProjectData& project);

// The id of the flight `selector` names in `flights` (ListFlights' order): "" or "latest" = the
// last, a date YYYY-MM-DD, or a number N = flight_id N. The error names the selector and lists
// the flights there are.
Result<std::int64_t> FindFlight(const std::vector<FlightSummary>& flights,
                                const std::string& selector);

// Makes the flight `selector` names the chosen one (swapping it with the current): "" or "latest"
// = the latest by date (ListFlights' last), a date YYYY-MM-DD, or a number N = flight_id N. The
// error names the selector and lists the flights there are.
Status SelectFlight(ProjectData& project, const std::string& selector);

// Adds `flight` to the project as a new flight (the next flight_id) and makes it the chosen one.
// Refuses (project unchanged) a date that is not YYYY-MM-DD or that another flight has.
Status AddFlight(ProjectData& project, ProjectFlight flight);

// A registered project from a map and its registration: the inputs' paths as given, the
// registration record, and the aligned database (ApplyRegistration).
ProjectData MakeRegisteredProject(SlamMap map, RegistrationRecord registration,
                                  std::string site_dir, std::string cad_model,
                                  std::string images_dir);

// Fills keyframe_cam_from_cad (TransformPose of each cam_from_map, metric translation) and
// point_in_cad (cad_from_map * position, metres) from map and registration.cad_from_map, sets
// registered, and clears keyframe_checks (they checked the previous poses).
void ApplyRegistration(ProjectFlight& project);

// True when both hold the same map with the same alignment (same keyframe ids, every point at the
// same CAD position): what was derived from one (planes) is valid for the other.
bool SameAlignedMap(const ProjectData& a, const ProjectData& b);

// The workstation's edits redone on a newer version of its file (SaveProjectMerging): the
// measurements in `mine` but not in `base` (the list as the window loaded or last saved it) are
// added to on_disk, with a new id where on_disk already uses theirs, and those in `base` but not
// in `mine` are removed from it; the same for the region's element names. What the other writer
// added or removed stays as it left it.
void MergeWorkstationEdits(ProjectData& on_disk, const std::vector<ProjectMeasurement>& base,
                           const std::vector<ProjectMeasurement>& mine,
                           const std::vector<std::string>& base_region,
                           const std::vector<std::string>& my_region);

struct ProjectSaveOptions {
  // Saving back to the file the project was loaded from: the file must still hold this revision
  // (ProjectData::revision as loaded), else the save is refused as a conflict and the file is left
  // as the other writer saved it (docs/project-format.md, "Two writers"). nullopt: replace
  // whatever the file holds (a new project, `--out`).
  std::optional<std::string> expected_revision;
  // Who saves, for the message another writer gets on a conflict ("plumbline planes").
  std::string writer = "plumbline";
  // For tests only: fail after writing this many tables inside the transaction (-1 = never), to
  // prove that a failed save leaves the previous file intact.
  int fail_after_tables_for_test = -1;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct ProjectSaveReport {
  std::string revision;  // the saved file's new revision; empty when not saved
  // The save was refused because the file changed since it was loaded (expected_revision).
  bool conflict = false;
  // Saves by SaveProjectMerging that met a conflict and redid their change on the newer file.
  int merges = 0;
};

// Writes the whole project in one transaction (replacing what the file held). Missing folders are
// created. Refuses (error, file untouched) to replace a file that is not a plumbline project or a
// project of a newer schema, and to save data that LoadProject would refuse (non-finite values,
// duplicate ids, references to missing cameras or keyframes). Precondition (throws): when
// registered, keyframe_cam_from_cad and point_in_cad are index-aligned with the map.
// Two processes saving one file are serialised around the final check and rename (a lock on the
// folder), so that of two writers that loaded the same revision exactly one succeeds.
Status SaveProject(const ProjectData& project, const std::filesystem::path& file,
                   const ProjectSaveOptions& options = {}, ProjectSaveReport* report = nullptr);

// Redoes one writer's change on the project as another writer left it; an Error when the change
// no longer applies (it then names what changed).
using ProjectChange = std::function<Status(ProjectData& on_disk)>;
// Saves `project` back to `file`, which it was loaded from (project.revision). When another
// writer saved the file since, the file is loaded again, `reapply` redoes this writer's change on
// it and the save is tried again (up to 3 times): nobody's work is dropped. Without `reapply`, a
// conflict is an Error saying who changed the file and when.
Status SaveProjectMerging(const ProjectData& project, const std::filesystem::path& file,
                          const ProjectChange& reapply, ProjectSaveOptions options = {},
                          ProjectSaveReport* report = nullptr);
// Reads a project; errors name the file: missing, not a SQLite database, not a plumbline project,
// a schema version this build does not know (older or newer), inconsistent rows. Opens the file
// read-only: loading never creates or modifies it (it does remove the temporary files that saves
// killed midway left beside it, once their process is gone).
Result<ProjectData> LoadProject(const std::filesystem::path& file);

// The paths a project names, as stored (resolve them with ResolveInputPath), read from its meta
// table alone: what opening a project needs before its tables are read, to start on the model
// at once. Errors as LoadProject's for the file and its meta table.
struct ProjectFilePaths {
  std::string site_dir, cad_model, images_dir;
};
Result<ProjectFilePaths> LoadProjectPaths(const std::filesystem::path& file);

}  // namespace plumbline
