// Ray tracing of the textured quads for the evaluation: the quads become a CadModel (one element
// per plane) so that the cad module's Embree BVH does the intersection.
#include <algorithm>
#include <cmath>

#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/image/bilinear.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline {

TexturedModelRenderer::TexturedModelRenderer(const TexturedModel& model) : model_(model) {
  quads_.source = "textured model";
  for (const TexturedPlane& p : model.planes) {
    CadElement e;
    e.name = p.plane.ChartName();
    ChartMesh mesh = MeshOf(p);
    for (const auto& c : mesh.positions) e.bbox.extend(c);
    e.vertices = std::move(mesh.positions);
    e.triangles = std::move(mesh.triangles);
    quads_.elements.push_back(std::move(e));
  }
  scene_ = std::make_unique<RayCaster>(quads_);
}

TexturedModelRenderer::~TexturedModelRenderer() = default;

TexturedView TexturedModelRenderer::Render(const Camera& camera, const Rigid3d& cam_from_cad,
                                           int threads, int supersample) const {
  TexturedView out;
  out.width = camera.width;
  out.height = camera.height;
  const size_t n = static_cast<size_t>(camera.width) * camera.height;
  out.rgb.assign(n * 3, 0);
  out.hit.assign(n, 0);
  out.filled.assign(n, 0);
  out.distance.assign(n, 0.f);
  const Eigen::Vector3d centre = cam_from_cad.Center();
  const Eigen::Quaterniond cad_from_cam = cam_from_cad.rotation.conjugate();
  const int aw = model_.atlas_width;
  const double texel = model_.texel_size_m;
  const int ss = std::max(1, supersample);
  std::vector<Rigid3d> plane_from_cad;
  for (const auto& p : model_.planes) plane_from_cad.push_back(p.plane.cad_from_plane.inverse());

  // The atlas colour where a ray hits a quad (bilinear, clamped inside the chart), and whether the
  // nearest texel is textured.
  auto shade = [&](const RayHit& hit, double rgb[3]) {
    const TexturedPlane& p = model_.planes[hit.element];
    const Eigen::Vector3d q = plane_from_cad[hit.element] * hit.point;
    const BilinearTaps<double> t = ClampedBilinearTaps<double>(
        q.x() / texel - 0.5, q.y() / texel - 0.5, p.width_px, p.height_px);
    auto at = [&](int cx, int cy, int c) {
      return static_cast<double>(
          model_.atlas_rgb[(static_cast<size_t>(p.atlas_y + cy) * aw + p.atlas_x + cx) * 3 + c]);
    };
    for (int c = 0; c < 3; ++c)
      rgb[c] = t.Mix(at(t.x0, t.y0, c), at(t.x1, t.y0, c), at(t.x0, t.y1, c), at(t.x1, t.y1, c));
    const int nx = static_cast<int>(std::lround(t.x)), ny = static_cast<int>(std::lround(t.y));
    return model_.atlas_mask[static_cast<size_t>(p.atlas_y + ny) * aw + p.atlas_x + nx] != 0;
  };

  ParallelFor(camera.height, threads, [&](int v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d dir = cad_from_cam * camera.RayFromPixel(Eigen::Vector2d(u, v));
      const auto hit = scene_->FirstHit(centre, dir);
      if (!hit) continue;
      const size_t idx = static_cast<size_t>(v) * camera.width + u;
      double rgb[3], sum[3] = {0, 0, 0};
      out.filled[idx] = shade(*hit, rgb) ? 1 : 0;
      out.hit[idx] = 1;
      out.distance[idx] = static_cast<float>(hit->distance);
      if (ss == 1) {
        for (int c = 0; c < 3; ++c) sum[c] = rgb[c];
      } else {
        // Sub-pixel grid as the site generator's renderer; a sub-ray that misses every quad takes
        // the centre's colour (the comparison is over facade pixels only).
        for (int sy = 0; sy < ss; ++sy)
          for (int sx = 0; sx < ss; ++sx) {
            const Eigen::Vector2d px(u + (sx + 0.5) / ss - 0.5, v + (sy + 0.5) / ss - 0.5);
            const auto sub = scene_->FirstHit(centre, cad_from_cam * camera.RayFromPixel(px));
            double s[3];
            if (sub) shade(*sub, s);
            for (int c = 0; c < 3; ++c) sum[c] += (sub ? s[c] : rgb[c]) / (ss * ss);
          }
      }
      for (int c = 0; c < 3; ++c)
        out.rgb[idx * 3 + c] = static_cast<std::uint8_t>(std::clamp(sum[c] + 0.5, 0.0, 255.0));
    }
  });
  return out;
}

}  // namespace plumbline
