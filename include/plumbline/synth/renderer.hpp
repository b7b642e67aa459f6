// Ray-traced keyframes of the as-built scene (Embree), through the distorted camera: each pixel's
// ray is the camera's own unprojection, so the images carry the lens distortion the pipeline must
// undo. Output buffers are plain arrays (no OpenCV in this header).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/synth/shading.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct RenderOptions {
  int supersample = 2;  // rays per pixel = supersample^2, on a regular sub-pixel grid
  int threads = 0;      // 0 = all hardware threads
  SceneLight light;     // the flight's sun and exposure

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct RenderedView {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgr;  // width * height * 3, row-major
  // Element index hit by the ray through each pixel centre, -1 for sky.
  std::vector<std::int32_t> labels;
  // Depth (z in the camera frame, metres) at each pixel centre, 0 for sky.
  std::vector<float> depth;
};

// The synthetic material of the surface a ray hit (the triangle's material index); concrete for
// a triangle without one. The renderer shades by it; the texture evaluation's references too.
SynthMaterial MaterialOfHit(const CadModel& model, const RayHit& hit);

// The ray through a (distorted) pixel centre, cast into the scene. CAD frame.
std::optional<RayHit> CastPixel(const RayCaster& scene, const Camera& camera,
                                const Rigid3d& cam_from_cad, const Eigen::Vector2d& pixel);

// The camera-frame rays of every sample of every pixel of one camera, unprojected once: the
// keyframes of a site share their camera, and unprojecting a distorted pixel (Newton iteration)
// was a third of the renderer's time when done per keyframe. Each ray is kept as its ideal
// normalised (x, y) in float (8 bytes; 1e-4 px at 1500 px focal length): 83 MB for 1920x1080
// with 2x2 samples. With supersample odd the middle sample is the pixel centre and doubles as
// the label ray; otherwise each pixel has one more ray, its centre's.
class ViewRays {
 public:
  ViewRays(const Camera& camera, int supersample, int threads = 0);

  const Camera& camera() const { return camera_; }
  int supersample() const { return supersample_; }
  int rays_per_pixel() const { return rays_per_pixel_; }
  // Index, among a pixel's rays, of its centre's (the label ray).
  int centre_ray() const { return centre_ray_; }
  // Unit camera-frame direction of ray r of pixel (u, v).
  Eigen::Vector3d Direction(int u, int v, int r) const;

 private:
  Camera camera_;
  int supersample_, rays_per_pixel_, centre_ray_;
  std::vector<float> xy_;  // (x, y) per ray, pixel-major, rows top to bottom
};

// Renders the scene; materials come from each element's triangle_material (SynthMaterial).
RenderedView RenderView(const RayCaster& scene, const ViewRays& rays, const Rigid3d& cam_from_cad,
                        const RenderOptions& options = {});
// The same for one view: builds its ViewRays first (options.supersample).
RenderedView RenderView(const RayCaster& scene, const Camera& camera, const Rigid3d& cam_from_cad,
                        const RenderOptions& options = {});

}  // namespace plumbline
