// What `register` and `eval paper` print of the keyframe check that follows a registration
// (metric/register_project.hpp): counts by state, the keyframes excluded or relocalised, the
// relocalised runs.
#pragma once

#include <nlohmann/json.hpp>

#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/project/project.hpp"

namespace plumbline::cli {

// Progress of the check on stderr, every 25 keyframes.
KeyframeCheckOptions CheckOptionsWithProgress();

// The summary for the command's output ({"error": ...} when an image could not be read).
nlohmann::json CheckSummaryJson(const ProjectData& project, const ModelCheckReport& r);

}  // namespace plumbline::cli
