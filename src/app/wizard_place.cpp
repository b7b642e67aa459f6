#include "wizard_place.hpp"

#include "plumbline/metric/keyframe_place.hpp"
#include "plumbline/spatial/project_planes.hpp"

namespace plumbline::app {

std::vector<int> ExcludedKeyframes(const ProjectData& project) {
  std::vector<int> out;
  for (std::size_t k = 0; k < project.keyframe_checks.size() && k < project.map.keyframes.size();
       ++k)
    if (project.keyframe_checks[k].state == "excluded") out.push_back(static_cast<int>(k));
  return out;
}

Result<std::shared_ptr<const WizardSession>> SessionForPlacing(const ProjectData& project,
                                                               const CadModel& cad,
                                                               const std::string& source) {
  std::vector<int> excluded = ExcludedKeyframes(project);
  if (excluded.empty())
    return Error{source + ": the keyframe check excluded no keyframes; there is nothing to place"};
  std::shared_ptr<WizardSession> session =
      SessionFromProject(project, cad, source, WizardKind::kPlace);
  session->placing = project;
  // PlaceByClicks reads the clicked group's images from here as it is; the stored (maybe
  // relative) path goes back into the project when it is saved.
  session->placing.images_dir = session->images_dir;
  session->excluded_keyframes = std::move(excluded);
  return std::shared_ptr<const WizardSession>(std::move(session));
}

Result<WizardResult> RunWizardPlacement(const WizardSession& session,
                                        const RegistrationClicks& clicks,
                                        const std::vector<float>& edge_positions) {
  WizardResult w;
  w.is_placement = true;
  const Keyframe* keyframe = session.map.FindKeyframe(clicks.keyframe);
  if (!keyframe) return Error{"the map has no keyframe " + std::to_string(clicks.keyframe)};
  w.keyframe_index = static_cast<int>(keyframe - session.map.keyframes.data());
  ProjectData project = session.placing;
  const PlaceReport placed = PlaceByClicks(project, session.cad, *session.scene, clicks);
  w.report = placed.registration;
  // Placing can fail after a registration that succeeded (the group still disagrees with the
  // model) or before any (the keyframe is not excluded): PlaceByClicks's verdict is the one shown.
  w.report.success = placed.success;
  if (!placed.message.empty()) w.report.message = placed.message;
  w.placed_keyframes = placed.keyframes;
  w.points_moved = placed.points_moved;
  w.keyframe_counts = placed.counts;
  if (!placed.success) return w;
  // The group's points are in the CAD frame now: the facade planes are fitted with them, as the
  // registration wizard fits them (the CLI leaves this to `plumbline planes`).
  if (!project.planes.empty()) FitProjectPlanes(&project);
  w.project = std::move(project);
  if (Status checked = AddClickChecks(w, session, clicks, edge_positions); !checked.ok())
    return checked.error();
  return w;
}

}  // namespace plumbline::app
