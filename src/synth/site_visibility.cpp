#include <algorithm>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/synth/site.hpp"

namespace plumbline {

Result<std::vector<bool>> WindowsSeenWhole(const Site& site) {
  auto asbuilt = LoadCadModel(site.asbuilt_model);
  if (!asbuilt) return asbuilt.error();
  const RayCaster scene(*asbuilt);
  std::vector<bool> out;
  for (const SiteWindowTruth& w : site.windows) {
    std::vector<Eigen::Vector3d> probes(w.asbuilt_corners.begin(), w.asbuilt_corners.end());
    probes.push_back(0.25 * (w.asbuilt_corners[0] + w.asbuilt_corners[1] + w.asbuilt_corners[2] + w.asbuilt_corners[3]));
    const bool seen = std::any_of(site.keyframes.begin(), site.keyframes.end(), [&](const SiteKeyframeTruth& k) {
      const Eigen::Vector3d centre = k.cam_from_cad.Center();
      return std::all_of(probes.begin(), probes.end(), [&](const Eigen::Vector3d& p) {
        const auto px = site.camera.Project(k.cam_from_cad * p);
        const Eigen::Vector3d d = p - centre;
        // The probe stops 2 cm short of the face, so the window's own frame is no occluder.
        return px && site.camera.IsInside(*px) && !scene.Occluded(centre, d.normalized(), 0, d.norm() - 0.02);
      });
    });
    out.push_back(seen);
  }
  return out;
}

}  // namespace plumbline
