// The synthetic-site generator: writes a site folder (read back by inputs/site.hpp, LoadSite) with
// the CAD model, the keyframe images, the SLAM map and the exact ground truth
// (docs/synthetic-site.md). What is evaluated against that truth lives in eval/.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/inputs/site_config.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// Called as work progresses: stage name, items done, items in the stage.
using ProgressFn = std::function<void(const std::string& stage, int done, int total)>;

struct SynthOptions {
  bool overwrite = false;  // replace an existing site folder
  int threads = 0;         // render threads, 0 = all
  ProgressFn progress;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct SynthReport {
  int keyframes = 0;
  std::size_t map_points = 0;
  std::size_t observations = 0;
  int windows = 0;
  std::size_t cad_triangles = 0;
  double seconds = 0;
  int flights = 1;  // a construction sequence's stages (SiteConfig::stages); totals above
};

// Generates the site into `out_dir`. Everything is written into a temporary folder beside it
// and moved into place at the end, so that a failed run never leaves a half-written site.
// With stages (a construction sequence), out_dir holds sequence.json and one site folder per
// stage, flights/<date>/, each a site of the same building (docs/synthetic-site.md, "Sequences").
Result<SynthReport> GenerateSite(const SiteConfig& config, const std::filesystem::path& out_dir,
                                 const SynthOptions& options = {});

}  // namespace plumbline
