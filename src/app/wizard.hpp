// The registration wizard's work (issue 6 item 2, paper section 5.1), without a window: what it
// registers (a site not yet registered, or the open project again), the vertex snap of a click on
// the model, and the run itself — RegisterMap on the four model corners and the four image clicks,
// then the checks the engineer looks at before relying on the result: each click's reprojection
// residual through the new pose of the clicked keyframe, and the CAD model's edges drawn onto that
// keyframe through the same pose and lens.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline::app {

// What the wizard registers: a site folder (saved as a new project), a project made from files
// and not registered yet (registered into its own file), the open project again, or the open
// project's excluded keyframes, placed by clicks of their own (wizard_place.hpp).
enum class WizardKind { kSite, kProject, kAgain, kPlace };
const char* WizardKindName(WizardKind kind);  // "site", "project", "again", "place"

struct WizardSession {
  WizardKind kind = WizardKind::kSite;
  std::string source;  // the site folder or project file it came from, for messages
  // The new project's inputs, absolute (Accept stores them relative to where it saves).
  std::string site_dir, cad_model, images_dir, map_source;
  std::string cad_fingerprint;  // CadFingerprint of cad, kept in the saved project for relinking
  // An unregistered project's own measurements and region, saved with its registration.
  std::vector<ProjectMeasurement> kept_measurements;
  std::vector<std::string> kept_region;
  SlamMap map;
  CadModel cad;
  std::unique_ptr<RayCaster> scene;  // refers to cad: the session never moves (shared_ptr)
  // kPlace: the open project as it is (images_dir absolute, as PlaceByClicks needs it), and the
  // keyframes its check excluded (indices into map.keyframes), which the keyframe chooser offers.
  ProjectData placing;
  std::vector<int> excluded_keyframes;
};

// A site folder (site.json: CAD model, SLAM map, images). Errors name the file.
Result<std::shared_ptr<const WizardSession>> OpenSiteSession(const std::filesystem::path& site_dir);
// The open project's map and model, to register it again (or, with kPlace, to place its excluded
// keyframes: SessionForPlacing fills in the rest). Its inputs are made absolute against `source`.
std::shared_ptr<WizardSession> SessionFromProject(const ProjectData& project, const CadModel& cad,
                                                  const std::string& source,
                                                  WizardKind kind = WizardKind::kAgain);
// An unregistered project (plumbline new, File > New project) read from `project_file`: its map,
// and its model and images resolved against the project file (project_paths.hpp). Errors name the
// model that does not load or the map that cannot be registered (fewer than two keyframes).
Result<std::shared_ptr<const WizardSession>> SessionFromUnregisteredProject(
    const ProjectData& project, const std::filesystem::path& project_file);

// Where the wizard's Save clicks writes by default: beside the project Accept saves,
// P.plumbline -> P.clicks.json ("clicks.json" when there is none yet).
std::string DefaultClicksPath(const std::string& out_path);

// The vertex of the element under a pick ray nearest the hit point (the paper's clicks are corners
// of an entity); nullopt when the ray misses the model.
struct SnappedVertex {
  int element = -1;
  Eigen::Vector3d vertex_in_cad = Eigen::Vector3d::Zero();
  double snap_distance_m = 0;
};
std::optional<SnappedVertex> SnapToVertex(const WizardSession& session,
                                          const Eigen::Vector3d& origin_in_cad,
                                          const Eigen::Vector3d& direction_in_cad);

struct WizardResult {
  RegistrationReport report;  // success false: message says why
  ProjectData project;  // registered, keyframes checked, planes fitted; only when report.success
  std::map<std::string, int>
      keyframe_counts;  // the keyframe check: agrees, undecided, excluded, relocalised
  int keyframe_index = 0;
  std::array<Eigen::Vector2d, 4> predicted_px{};  // each CAD corner through the new pose
  std::array<double, 4> residuals_px{};           // |predicted - clicked|
  double rms_px = 0;
  // The model's edges on the keyframe (distorted pixels), visible stretches only.
  std::vector<std::vector<Eigen::Vector2d>> edges_px;
  // A placement (kPlace): the group PlaceByClicks placed, or would have (report.success and
  // report.message say whether, and why not), and how many of its points moved.
  bool is_placement = false;
  std::vector<std::int64_t> placed_keyframes;
  int points_moved = 0;
};

// After a successful run: each CAD corner through the clicked keyframe's new pose in w.project
// (predicted_px, residuals_px, rms_px) and the model's edges on that keyframe (edges_px).
// w.keyframe_index must be set; errors when the keyframe names a camera the map lacks.
Status AddClickChecks(WizardResult& w, const WizardSession& session,
                      const RegistrationClicks& clicks, const std::vector<float>& edge_positions);

// edge_positions: two CAD points per edge (x y z x y z), e.g. ModelMesh::edge_positions.
// Fails (Error) only for a click set that cannot be read; a registration that does not converge is
// a WizardResult with report.success false.
Result<WizardResult> RunWizardRegistration(const WizardSession& session,
                                           const RegistrationClicks& clicks,
                                           const std::vector<float>& edge_positions);

// The edges through a camera: each sampled at `samples` points, the samples behind the camera,
// outside the image (plus a margin) or hidden by the model dropped, the rest joined into polylines.
std::vector<std::vector<Eigen::Vector2d>> ReprojectEdges(const Camera& camera,
                                                         const Rigid3d& cam_from_cad,
                                                         const RayCaster& scene,
                                                         const std::vector<float>& edge_positions,
                                                         int samples = 8);

// Registering an open project again keeps its measurements (same keyframe, same pixels); their
// distances were measured under the old poses. Measures each again on `project` (registered, with
// planes) and `cad`: distance, sigma, method and element are replaced. A measurement that fails
// now (its keyframe gone, its points off every plane) keeps its old figures and is counted in
// the result, which is the number of those.
Result<int> RemeasureUnderNewRegistration(ProjectData& project, const CadModel& cad);

}  // namespace plumbline::app
