// Quality of a textured model against a site's ground truth (issue 7, item 3): the textured quads
// are ray-traced (Embree, bilinear texture lookup) from novel viewpoints and compared with the
// as-built scene rendered by the site generator's own renderer from the same viewpoints.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/eval/edge_locator.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/texture/texture.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// An image rendered from the textured model.
struct TexturedView {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;     // R G B, row-major
  std::vector<std::uint8_t> hit;     // 1 where the ray hits a quad
  std::vector<std::uint8_t> filled;  // 1 where it hits a textured texel (not a hole)
  std::vector<float> distance;       // along the ray to the quad, metres (0 where no quad is hit)
};

// Ray-traces the textured quads: first hit, bilinear lookup in the atlas. Thread-safe once built.
class TexturedModelRenderer {
 public:
  explicit TexturedModelRenderer(const TexturedModel& model);  // the model must outlive it
  ~TexturedModelRenderer();
  // supersample > 1 averages supersample^2 rays per pixel on a regular grid (as the site
  // generator's renderer does); hit, filled and distance are those of the pixel centre.
  TexturedView Render(const Camera& camera, const Rigid3d& cam_from_cad, int threads = 0,
                      int supersample = 1) const;

 private:
  const TexturedModel& model_;
  CadModel quads_;  // one element per plane, two triangles
  std::unique_ptr<RayCaster> scene_;
};

// Viewpoints that are no keyframe's: between consecutive keyframes and moved off the flight path
// (out from, towards, above and along the facade), each looking at the facade point that the nearer
// keyframe's optical axis hits on the as-built model. Deterministic.
std::vector<Rigid3d> NovelViewPoses(const Site& site, const RayCaster& asbuilt_scene, int count);

struct TextureEvalOptions {
  int views = 10;
  int threads = 0;
  // The textured model is rendered with this many rays per pixel and axis; 0 = the site's own
  // supersampling, as the as-built truth is rendered.
  int supersample = 0;
  // Window edges at least this long in a view are measured; the locator searches search_px
  // either side of the projected as-built edge, under the frame width (7 cm: 7+ px at the sites'
  // distances), so the frame's inner edge (frame to glass) is never taken for the outer one.
  int min_edge_length_px = 40;
  double max_edge_view_angle_deg = 60;  // windows seen more obliquely than this are not measured
  EdgeLocatorOptions edge_locator;
  // When set, each novel view's render is written there as <views_prefix>_<i>.png (and the truth
  // as truth_<i>.png by RenderTruthViews), for looking at.
  std::string views_dir;
  std::string views_prefix = "textured";

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct ViewQuality {
  Rigid3d cam_from_cad;
  std::int64_t facade_pixels = 0;  // the quads hit and the as-built building (not sky, not ground)
  std::int64_t hole_pixels = 0;    // of those, on an untextured texel
  double psnr_db = 0;              // over the textured facade pixels, RGB, peak 255
  double ssim = 0;             // grey, 11x11 Gaussian window (sigma 1.5), mean over those pixels
  int edges = 0;               // window edges located in the as-built render and the model's
  double edge_max_dev_px = 0;  // largest deviation of an edge's samples from its fitted line
  double truth_edge_max_dev_px = 0;  // the same measured on the as-built render (the floor)
};

// PSNR over one class of facade pixels, by the as-built surface at the pixel centre: its material
// and whether it lies on the textured quad the model's ray hits (within on_plane_m along the ray)
// or off it (recessed glass, frame reveals, column and slab sides: what a plane cannot show).
struct PsnrClass {
  std::string name;  // "brick on plane", "glass off plane", ...
  std::int64_t pixels = 0;
  double psnr_db = 0;
};

struct TextureEvalReport {
  std::vector<ViewQuality> views;
  double mean_psnr_db = 0, mean_ssim = 0;
  double facade_hole_fraction = 0;  // hole pixels over facade pixels, all views
  // Texel coverage against the truth: texels of the model's planes that some keyframe sees
  // unoccluded in the as-built scene (true poses), and the fraction of those that are textured.
  std::int64_t truth_seen_texels = 0;
  double texel_coverage = 0;
  // PSNR over all textured facade pixels of all views together (the mean of the views' PSNR is
  // mean_psnr_db), and split by class.
  double pooled_psnr_db = 0;
  std::vector<PsnrClass> classes;
  // Window edges: located in the as-built render (truth_edges), and of those, located in the
  // model's render on at least half the same scan lines (edges). Per edge the largest and RMS
  // perpendicular residual of its fitted line; offset: the model's line from the truth's, px.
  int truth_edges = 0, edges = 0;
  double edge_max_dev_px = 0, edge_p95_dev_px = 0, edge_median_dev_px = 0, edge_median_rms_px = 0;
  double edges_within_1px = 0;  // fraction of edges whose largest residual is under 1 px
  double edge_offset_median_px = 0, edge_offset_p95_px = 0;
  double truth_edge_max_dev_px = 0, truth_edge_p95_dev_px = 0, truth_edge_median_dev_px = 0;
  double truth_edge_median_rms_px = 0;
  double seconds = 0;
};

// `asbuilt` is the site's truth/asbuilt.glb loaded with LoadCadModel and RemapToSynthMaterials
// applied (the renderer shades by SynthMaterial index).
// The as-built renders are the expensive part; render them once and evaluate several models.
struct TruthViews {
  Camera camera;  // the site camera without lens distortion: straight edges stay straight
  std::vector<Rigid3d> poses;
  std::vector<std::vector<std::uint8_t>> rgb;     // R G B
  std::vector<std::vector<std::int32_t>> labels;  // as-built element per pixel, -1 sky
};
TruthViews RenderTruthViews(const Site& site, const RayCaster& asbuilt_scene,
                            const TextureEvalOptions& options = {});

// Reference textures for the evaluation: the model's planes and atlas layout, every texel
// coloured from the as-built scene itself (the site generator's shading, supersample^2 rays per
// texel), so that no registration, resampling or compression error is left:
//  - kOrthographic: seen along the plane's normal from outside (what a planar texture of a view
//    straight on shows: the front faces of proud elements, the glass reflecting the normal's sky);
//  - kBestKeyframe: seen from the keyframe the ortho method's score prefers (true poses, the
//    as-built scene for occlusion), i.e. the truth as those views saw it, warped via the plane.
// Rendered from novel views, they bound what a planar texture of this texel size can score.
enum class ReferenceTexture { kOrthographic, kBestKeyframe };
TexturedModel RenderReferenceTexture(const TexturedModel& layout, const Site& site,
                                     const RayCaster& asbuilt_scene, ReferenceTexture kind,
                                     int supersample = 2, int threads = 0);

TextureEvalReport EvaluateTexture(const Site& site, const CadModel& asbuilt,
                                  const RayCaster& asbuilt_scene, const TruthViews& truth,
                                  const TexturedModel& model,
                                  const TextureEvalOptions& options = {});

}  // namespace plumbline
