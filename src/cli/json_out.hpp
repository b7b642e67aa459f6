// JSON shapes the subcommands share (header-only; nlohmann stays in the CLI).
#pragma once

#include <nlohmann/json.hpp>

#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/inputs/project_inputs.hpp"

namespace plumbline::cli {

// {"scale", "rotation_wxyz", "translation"}: the Sim3 contract of register's report and info.
inline nlohmann::json SimJson(const Sim3d& s) {
  return {{"scale", s.scale},
          {"rotation_wxyz", {s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z()}},
          {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}}};
}

// A project's missing inputs as ["model /where/it/was", ...] (info, relink).
inline nlohmann::json MissingJson(const ProjectData& project, const std::filesystem::path& file) {
  nlohmann::json out = nlohmann::json::array();
  for (const MissingInput& m : MissingInputs(project, file)) out.push_back(m.Describe());
  return out;
}

}  // namespace plumbline::cli
