#include "plumbline/synth/renderer.hpp"

#include <algorithm>
#include <cmath>

#include "plumbline/synth/shading.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline {

SynthMaterial MaterialOfHit(const CadModel& model, const RayHit& hit) {
  const CadElement& e = model.elements[hit.element];
  if (hit.triangle < 0 || hit.triangle >= static_cast<int>(e.triangle_material.size()))
    return SynthMaterial::kConcrete;
  const int m = e.triangle_material[hit.triangle];
  return m >= 0 && m < static_cast<int>(SynthMaterial::kCount) ? static_cast<SynthMaterial>(m)
                                                               : SynthMaterial::kConcrete;
}

std::optional<RayHit> CastPixel(const RayCaster& scene, const Camera& camera,
                                const Rigid3d& cam_from_cad, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d ray_in_cam = camera.RayFromPixel(pixel);
  const Eigen::Quaterniond cad_from_cam = cam_from_cad.rotation.conjugate();
  return scene.FirstHit(cam_from_cad.Center(), cad_from_cam * ray_in_cam);
}

RenderedView RenderView(const RayCaster& scene, const Camera& camera, const Rigid3d& cam_from_cad,
                        const RenderOptions& options) {
  const Status valid = options.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  RenderedView out;
  out.width = camera.width;
  out.height = camera.height;
  const size_t n = static_cast<size_t>(camera.width) * camera.height;
  out.bgr.assign(n * 3, 0);
  out.labels.assign(n, -1);
  out.depth.assign(n, 0.f);
  const int ss = std::max(1, options.supersample);
  const Eigen::Vector3d centre = cam_from_cad.Center();
  const Eigen::Quaterniond cad_from_cam = cam_from_cad.rotation.conjugate();
  const Eigen::Vector3d forward = cad_from_cam * Eigen::Vector3d::UnitZ();

  // Rows one at a time (ParallelFor): each pixel is written by one row only, so the image does not
  // depend on the thread count.
  ParallelFor(camera.height, options.threads, [&](int v) {
    for (int u = 0; u < camera.width; ++u) {
      const size_t idx = static_cast<size_t>(v) * camera.width + u;
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          // Sub-pixel grid; with ss odd the middle sample is the pixel centre.
          const Eigen::Vector2d px(u + (sx + 0.5) / ss - 0.5, v + (sy + 0.5) / ss - 0.5);
          const Eigen::Vector3d dir = cad_from_cam * camera.RayFromPixel(px);
          const auto hit = scene.FirstHit(centre, dir);
          sum +=
              hit ? ShadeSurface(MaterialOfHit(scene.model(), *hit), hit->point, hit->normal, dir)
                  : ShadeSky(dir);
        }
      sum /= static_cast<float>(ss * ss);
      for (int c = 0; c < 3; ++c) {
        const float value = std::clamp(sum[2 - c], 0.f, 1.f);  // RGB -> BGR
        out.bgr[idx * 3 + c] = static_cast<std::uint8_t>(std::lround(value * 255.f));
      }
      const auto hit = scene.FirstHit(centre, cad_from_cam * camera.RayFromPixel({u, v}));
      if (hit) {
        out.labels[idx] = hit->element;
        out.depth[idx] = static_cast<float>((hit->point - centre).dot(forward));
      }
    }
  });
  return out;
}

}  // namespace plumbline
