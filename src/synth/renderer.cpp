#include "plumbline/synth/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

ViewRays::ViewRays(const Camera& camera, int supersample, int threads)
    : camera_(camera), supersample_(std::max(1, supersample)) {
  const int ss = supersample_;
  rays_per_pixel_ = ss % 2 == 1 ? ss * ss : ss * ss + 1;
  centre_ray_ = ss % 2 == 1 ? (ss / 2) * ss + ss / 2 : ss * ss;
  xy_.resize(static_cast<size_t>(camera.width) * camera.height * rays_per_pixel_ * 2);
  ParallelFor(camera.height, threads, [&](int v) {
    size_t k = static_cast<size_t>(v) * camera.width * rays_per_pixel_ * 2;
    for (int u = 0; u < camera.width; ++u) {
      auto put = [&](const Eigen::Vector2d& px) {
        const Eigen::Vector2d xy = camera.NormalizedFromPixel(px);
        xy_[k++] = static_cast<float>(xy.x());
        xy_[k++] = static_cast<float>(xy.y());
      };
      // Sub-pixel grid; with ss odd the middle sample is exactly the pixel centre.
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) put({u + (sx + 0.5) / ss - 0.5, v + (sy + 0.5) / ss - 0.5});
      if (ss % 2 == 0) put({u, v});
    }
  });
}

Eigen::Vector3d ViewRays::Direction(int u, int v, int r) const {
  const size_t k = ((static_cast<size_t>(v) * camera_.width + u) * rays_per_pixel_ + r) * 2;
  return Eigen::Vector3d(xy_[k], xy_[k + 1], 1.0).normalized();
}

RenderedView RenderView(const RayCaster& scene, const ViewRays& rays, const Rigid3d& cam_from_cad,
                        const RenderOptions& options) {
  const Status valid = options.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  PLUMBLINE_CHECK(options.supersample == rays.supersample(),
                  "the view's rays were made for another supersample");
  const Camera& camera = rays.camera();
  RenderedView out;
  out.width = camera.width;
  out.height = camera.height;
  const size_t n = static_cast<size_t>(camera.width) * camera.height;
  out.bgr.assign(n * 3, 0);
  out.labels.assign(n, -1);
  out.depth.assign(n, 0.f);
  const int ss = rays.supersample();
  const int per_pixel = rays.rays_per_pixel();
  const Eigen::Vector3d centre = cam_from_cad.Center();
  const Eigen::Matrix3d cad_from_cam = cam_from_cad.rotation.conjugate().toRotationMatrix();
  const Eigen::Vector3d forward = cad_from_cam.col(2);

  // Rows one at a time (ParallelFor): each pixel is written by one row only, so the image does not
  // depend on the thread count. A row's rays go to Embree as one stream.
  ParallelFor(camera.height, options.threads, [&](int v) {
    thread_local std::vector<Eigen::Vector3d> dirs;
    thread_local std::vector<std::optional<RayHit>> hits;
    dirs.resize(static_cast<size_t>(camera.width) * per_pixel);
    hits.resize(dirs.size());
    size_t k = 0;
    for (int u = 0; u < camera.width; ++u)
      for (int r = 0; r < per_pixel; ++r) dirs[k++] = cad_from_cam * rays.Direction(u, v, r);
    scene.FirstHits(centre, dirs, hits);
    for (int u = 0; u < camera.width; ++u) {
      const size_t idx = static_cast<size_t>(v) * camera.width + u;
      const size_t first = static_cast<size_t>(u) * per_pixel;
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (int s = 0; s < ss * ss; ++s) {
        const auto& hit = hits[first + s];
        const Eigen::Vector3d& dir = dirs[first + s];
        sum += hit ? ShadeSurface(MaterialOfHit(scene.model(), *hit), hit->point, hit->normal, dir,
                                  options.light)
                   : ShadeSky(dir, options.light);
      }
      sum /= static_cast<float>(ss * ss);
      for (int c = 0; c < 3; ++c) {
        const float value = std::clamp(sum[2 - c], 0.f, 1.f);  // RGB -> BGR
        out.bgr[idx * 3 + c] = static_cast<std::uint8_t>(std::lround(value * 255.f));
      }
      const auto& hit = hits[first + rays.centre_ray()];
      if (hit) {
        out.labels[idx] = hit->element;
        out.depth[idx] = static_cast<float>((hit->point - centre).dot(forward));
      }
    }
  });
  return out;
}

RenderedView RenderView(const RayCaster& scene, const Camera& camera, const Rigid3d& cam_from_cad,
                        const RenderOptions& options) {
  const Status valid = options.Check();
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  return RenderView(scene, ViewRays(camera, options.supersample, options.threads), cam_from_cad,
                    options);
}

}  // namespace plumbline
