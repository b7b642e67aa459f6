// RenderReferenceTexture (texture_eval.hpp): the model's atlas recoloured from the as-built scene
// with the site generator's own shading, for the upper bounds of the evaluation.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "plumbline/cad/visibility.hpp"
#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/synth/renderer.hpp"
#include "plumbline/synth/shading.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline {
namespace {

// What the ray from `origin` along `dir` sees in the as-built scene, linear RGB in [0, 1].
Eigen::Vector3f Shade(const RayCaster& scene, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& dir) {
  const auto hit = scene.FirstHit(origin, dir);
  return hit ? ShadeSurface(MaterialOfHit(scene.model(), *hit), hit->point, hit->normal, dir)
             : ShadeSky(dir);
}

}  // namespace

TexturedModel RenderReferenceTexture(const TexturedModel& layout, const Site& site,
                                     const RayCaster& asbuilt_scene, ReferenceTexture kind,
                                     int supersample, int threads) {
  TexturedModel out = layout;
  const int ss = std::max(1, supersample);
  const double texel = layout.texel_size_m;
  const double cos_min = std::cos(80 * std::numbers::pi / 180);
  const ImageProjector projector(site.camera);
  const double focal = 0.5 * (site.camera.fx + site.camera.fy);
  std::vector<KeyframeView> views;
  for (const auto& kf : site.keyframes)
    views.emplace_back(kf.cam_from_cad, site.camera, &projector);
  // The obliqueness is tested below, not by the visibility test: its cosine is the score's.
  const VisibilityOptions visibility{.margin_px = 1.0, .occlusion_margin_m = 0.03};
  for (const TexturedPlane& p : layout.planes) {
    const Eigen::Matrix3d R = p.plane.cad_from_plane.R();
    const Eigen::Vector3d origin = p.plane.cad_from_plane.translation, right = R.col(0),
                          down = R.col(1);
    const Eigen::Vector3d outward = p.plane.outward_normal;
    ParallelFor(p.height_px, threads, [&](int j) {
      std::vector<std::pair<double, int>> scored;
      for (int i = 0; i < p.width_px; ++i) {
        const size_t a = static_cast<size_t>(p.atlas_y + j) * layout.atlas_width + p.atlas_x + i;
        if (!layout.atlas_mask[a]) continue;
        const Eigen::Vector3d x = origin + ((i + 0.5) * texel) * right + ((j + 0.5) * texel) * down;
        Eigen::Vector3d from = x + 1.0 * outward;  // orthographic: 1 m out, past every proud face
        bool perspective = false;
        if (kind == ReferenceTexture::kBestKeyframe) {
          // The ortho method's choice, with true poses: best f cos^2 / d, unoccluded.
          scored.clear();
          for (size_t k = 0; k < site.keyframes.size(); ++k) {
            const Eigen::Vector3d to_camera = views[k].centre - x;
            const double dist = to_camera.norm(), cosine = to_camera.dot(outward) / dist;
            if (cosine < cos_min || !ProjectIntoView(views[k], x, visibility).visible()) continue;
            scored.emplace_back(focal * cosine * cosine / dist, static_cast<int>(k));
          }
          std::sort(scored.begin(), scored.end(), std::greater<>());
          for (const auto& [score, k] : scored) {
            if (!Unoccluded(asbuilt_scene, views[k], x, visibility)) continue;
            from = views[k].centre;
            perspective = true;
            break;
          }
        }
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        for (int sy = 0; sy < ss; ++sy)
          for (int sx = 0; sx < ss; ++sx) {
            const Eigen::Vector3d y = x + (((sx + 0.5) / ss - 0.5) * texel) * right +
                                      (((sy + 0.5) / ss - 0.5) * texel) * down;
            const Eigen::Vector3d dir =
                perspective ? Eigen::Vector3d((y - from).normalized()) : Eigen::Vector3d(-outward);
            sum +=
                Shade(asbuilt_scene, perspective ? from : Eigen::Vector3d(y + 1.0 * outward), dir);
          }
        sum /= static_cast<float>(ss * ss);
        for (int c = 0; c < 3; ++c)
          out.atlas_rgb[3 * a + c] =
              static_cast<std::uint8_t>(std::lround(std::clamp(sum[c], 0.f, 1.f) * 255.f));
      }
    });
  }
  return out;
}

}  // namespace plumbline
