// The time now as ISO 8601 UTC ("2026-12-22T14:00:00Z"), seconds resolution: what a project's
// save stamp, a measurement's creation time and a BCF topic's date hold.
#pragma once

#include <string>

namespace plumbline {

std::string UtcNowIso8601();

}  // namespace plumbline
