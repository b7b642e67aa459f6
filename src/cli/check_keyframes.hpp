// What `register` and `eval paper` share: every keyframe of a registered project checked against
// the model and, where the check excluded a run, re-localised (metric/keyframe_check.hpp,
// keyframe_relocalise.hpp); the verdicts and any corrected poses go into the project.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline::cli {

// `project_file`: where the project is (or will be) saved, which its stored paths are relative to.
// Returns the summary for the command's output ({"error": ...} when an image cannot be read).
// With `again` (metric/keyframe_relocalise.hpp), a check that excludes keyframes is followed by a
// registration without them; `registration` and project.registration are then the new one.
nlohmann::json CheckKeyframesInto(ProjectData& project, const CadModel& cad, const std::filesystem::path& project_file,
                                  RegistrationReport& registration, const RegistrationAgain& again = {});

}  // namespace plumbline::cli
