// Placing the keyframes the check excluded, from the window (issue 12, "the same in the window";
// docs/inputs.md "A map can be wrong; the model can tell"): the wizard on the open project in its
// place mode offers the excluded keyframes; four corners clicked on the model and the same four in
// one of them run PlaceByClicks (metric/keyframe_place.hpp), which registers that keyframe's group
// on its own and checks it against the model again, as `plumbline place PROJECT --clicks FILE`
// does. Without a window, so that the work can be tested on the CPU.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wizard.hpp"

namespace plumbline::app {

// The keyframes `project`'s check excluded, as indices into project.map.keyframes, in map order.
std::vector<int> ExcludedKeyframes(const ProjectData& project);

// The place-mode session on the open project (read from `source`, its file): its map and model,
// the project itself with its images folder made absolute, and its excluded keyframes. Errors when
// it has none to place.
Result<std::shared_ptr<const WizardSession>> SessionForPlacing(const ProjectData& project,
                                                               const CadModel& cad,
                                                               const std::string& source);

// PlaceByClicks on a copy of session.placing with the clicks (their keyframe one of the excluded).
// A refusal (the keyframe is not excluded, the registration fails, the group is still excluded) is
// a WizardResult with report.success false and PlaceByClicks's message. On success `project` is
// the placed project (its planes fitted again when it had planes, since its points moved),
// keyframe_counts the check's counts after, and the clicks' residuals and the model's edges are
// through the clicked keyframe's new pose, as for a registration (AddClickChecks).
Result<WizardResult> RunWizardPlacement(const WizardSession& session,
                                        const RegistrationClicks& clicks,
                                        const std::vector<float>& edge_positions);

}  // namespace plumbline::app
