// The synthetic-site generator: writes a site folder (read back by inputs/site.hpp, LoadSite) with
// the CAD model, the keyframe images, the SLAM map and the exact ground truth
// (docs/synthetic-site.md); and the as-built visibility truth that needs its renderer.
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
};

struct SynthReport {
  int keyframes = 0;
  std::size_t map_points = 0;
  std::size_t observations = 0;
  int windows = 0;
  std::size_t cad_triangles = 0;
  double seconds = 0;
};

// Generates the site into `out_dir`. Everything is written into a temporary folder beside it
// and moved into place at the end, so that a failed run never leaves a half-written site.
Result<SynthReport> GenerateSite(const SiteConfig& config, const std::filesystem::path& out_dir,
                                 const SynthOptions& options = {});

// Per site.windows entry: whether some keyframe's true pose shows the as-built window whole — its
// four corners and centre project inside the image, each unoccluded in the as-built scene.
Result<std::vector<bool>> WindowsSeenWhole(const Site& site);
// The same per keyframe: [window][site keyframe] (site.windows, site.keyframes order).
Result<std::vector<std::vector<bool>>> WindowsSeenWholeBy(const Site& site);

// The clicks an engineer would make in one keyframe (named by its image file name): the design
// corners of the window its true pose shows whole nearest the image centre (one built as designed
// when there is one, as the engineer registers on an element built to plan), and that window's
// as-built corners projected through the true pose, with the site's click noise (seeded).
// For placing a group of keyframes with clicks of its own where the site's clicks are elsewhere.
Result<SiteClicks> ClicksFromTruth(const Site& site, const std::string& image, std::uint64_t seed);

}  // namespace plumbline
