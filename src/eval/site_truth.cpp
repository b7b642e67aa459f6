#include <algorithm>
#include <random>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/eval/site_truth.hpp"

namespace plumbline {

namespace {

bool ShowsWhole(const Site& site, const RayCaster& asbuilt, const SiteKeyframeTruth& k,
                const SiteWindowTruth& w) {
  std::vector<Eigen::Vector3d> probes(w.asbuilt_corners.begin(), w.asbuilt_corners.end());
  probes.push_back(0.25 * (w.asbuilt_corners[0] + w.asbuilt_corners[1] + w.asbuilt_corners[2] +
                           w.asbuilt_corners[3]));
  const KeyframeView view(k.cam_from_cad, site.camera);
  const VisibilityOptions in_image{.margin_px = 0, .guard_field_of_view = false};
  return std::all_of(probes.begin(), probes.end(), [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - view.centre;
    // The probe stops 2 cm short of the face, so the window's own frame is no occluder. Not
    // Unoccluded: it hands the caster p - centre, this unit ray; the caster normalises either, and
    // the two can differ in the last bit (kept for identical truth).
    return ProjectIntoView(view, p, in_image).visible() &&
           !asbuilt.Occluded(view.centre, d.normalized(), 0, d.norm() - 0.02);
  });
}

}  // namespace

Result<std::vector<std::vector<bool>>> WindowsSeenWholeBy(const Site& site) {
  auto asbuilt = LoadCadModel(site.asbuilt_model);
  if (!asbuilt) return asbuilt.error();
  const RayCaster scene(*asbuilt);
  std::vector<std::vector<bool>> out(site.windows.size(),
                                     std::vector<bool>(site.keyframes.size(), false));
  for (std::size_t w = 0; w < site.windows.size(); ++w)
    for (std::size_t k = 0; k < site.keyframes.size(); ++k)
      out[w][k] = ShowsWhole(site, scene, site.keyframes[k], site.windows[w]);
  return out;
}

Result<std::vector<bool>> WindowsSeenWhole(const Site& site) {
  auto by = WindowsSeenWholeBy(site);
  if (!by) return by.error();
  std::vector<bool> out;
  for (const std::vector<bool>& row : *by)
    out.push_back(std::any_of(row.begin(), row.end(), [](bool b) { return b; }));
  return out;
}

Result<SiteClicks> ClicksFromTruth(const Site& site, const std::string& image, std::uint64_t seed) {
  const auto kf =
      std::find_if(site.keyframes.begin(), site.keyframes.end(), [&](const SiteKeyframeTruth& k) {
        return std::filesystem::path(k.image).filename() == std::filesystem::path(image).filename();
      });
  if (kf == site.keyframes.end())
    return Error{site.dir.string() + ": no keyframe with the image " + image};
  auto asbuilt = LoadCadModel(site.asbuilt_model);
  if (!asbuilt) return asbuilt.error();
  const RayCaster scene(*asbuilt);
  const Eigen::Vector2d image_centre(0.5 * site.camera.width, 0.5 * site.camera.height);
  // The engineer registers on an element built to plan, as the site's own clicks do: a window
  // built wider than designed would shift the placement by half the difference.
  auto as_designed = [](const SiteWindowTruth& w) {
    for (int i = 0; i < 4; ++i)
      if ((w.asbuilt_corners[i] - w.design_corners[i]).norm() > 1e-3) return false;
    return true;
  };
  const SiteWindowTruth* best = nullptr;
  double best_distance = 0;
  bool best_as_designed = false;
  for (const SiteWindowTruth& w : site.windows) {
    if (!ShowsWhole(site, scene, *kf, w)) continue;
    const Eigen::Vector3d centre = 0.25 * (w.asbuilt_corners[0] + w.asbuilt_corners[1] +
                                           w.asbuilt_corners[2] + w.asbuilt_corners[3]);
    const double d = (*site.camera.Project(kf->cam_from_cad * centre) - image_centre).norm();
    const bool designed = as_designed(w);
    if (!best || (designed && !best_as_designed) ||
        (designed == best_as_designed && d < best_distance))
      best = &w, best_distance = d, best_as_designed = designed;
  }
  if (!best) return Error{image + ": its true pose shows no window whole, nothing to click"};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  SiteClicks clicks;
  clicks.element = best->element;
  clicks.keyframe = static_cast<int>(kf->id);
  for (int i = 0; i < 4; ++i) {
    clicks.cad_points[i] = best->design_corners[i];
    clicks.pixels_true[i] = *site.camera.Project(kf->cam_from_cad * best->asbuilt_corners[i]);
    clicks.pixels[i] = clicks.pixels_true[i] +
                       site.config.click_noise_px * Eigen::Vector2d(gauss(rng), gauss(rng));
  }
  return clicks;
}

}  // namespace plumbline
