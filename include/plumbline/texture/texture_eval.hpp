// Quality of a textured model against a site's ground truth (issue 7, item 3): the textured quads
// are ray-traced (Embree, bilinear texture lookup) from novel viewpoints and compared with the
// as-built scene rendered by the site generator's own renderer from the same viewpoints.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/synth/site.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline {

// An image rendered from the textured model.
struct TexturedView {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;     // R G B, row-major
  std::vector<std::uint8_t> hit;     // 1 where the ray hits a quad
  std::vector<std::uint8_t> filled;  // 1 where it hits a textured texel (not a hole)
};

// Ray-traces the textured quads: first hit, bilinear lookup in the atlas. Thread-safe once built.
class TexturedModelRenderer {
 public:
  explicit TexturedModelRenderer(const TexturedModel& model);  // the model must outlive it
  ~TexturedModelRenderer();
  TexturedView Render(const Camera& camera, const Rigid3d& cam_from_cad, int threads = 0) const;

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
  // Only these many pixels of the edge search on each side of the true window edge (rendered px).
  double edge_search_px = 3;  // under the frame width (7 cm: 7+ px at the sites' distances), so the
                              // frame's inner edge (frame to glass) is never taken for the outer one
  double edge_sample_step_px = 4;
  int min_edge_length_px = 40;
  // When set, each novel view's render is written there as <views_prefix>_<i>.png (and the truth
  // as truth_<i>.png by RenderTruthViews), for looking at.
  std::string views_dir;
  std::string views_prefix = "textured";
};

struct ViewQuality {
  Rigid3d cam_from_cad;
  std::int64_t facade_pixels = 0;  // the quads hit and the as-built building (not sky, not ground)
  std::int64_t hole_pixels = 0;    // of those, on an untextured texel
  double psnr_db = 0;              // over the textured facade pixels, RGB, peak 255
  double ssim = 0;                 // grey, 11x11 Gaussian window (sigma 1.5), mean over those pixels
  int edges = 0;                   // window edges measured
  double edge_max_dev_px = 0;      // largest deviation of an edge's samples from its fitted line
  double truth_edge_max_dev_px = 0;  // the same measured on the as-built render (the floor)
};

struct TextureEvalReport {
  std::vector<ViewQuality> views;
  double mean_psnr_db = 0, mean_ssim = 0;
  double facade_hole_fraction = 0;  // hole pixels over facade pixels, all views
  // Texel coverage against the truth: texels of the model's planes that some keyframe sees
  // unoccluded in the as-built scene (true poses), and the fraction of those that are textured.
  std::int64_t truth_seen_texels = 0;
  double texel_coverage = 0;
  int edges = 0;
  double edge_max_dev_px = 0, edge_p95_dev_px = 0, edge_median_dev_px = 0;
  double truth_edge_max_dev_px = 0, truth_edge_p95_dev_px = 0;
  double seconds = 0;
};

// `asbuilt` is the site's truth/asbuilt.glb loaded with LoadCadModel and RemapToSynthMaterials
// applied (the renderer shades by SynthMaterial index).
// The as-built renders are the expensive part; render them once and evaluate several models.
struct TruthViews {
  Camera camera;  // the site camera without lens distortion: straight edges stay straight
  std::vector<Rigid3d> poses;
  std::vector<std::vector<std::uint8_t>> rgb;  // R G B
  std::vector<std::vector<std::int32_t>> labels;  // as-built element per pixel, -1 sky
};
TruthViews RenderTruthViews(const Site& site, const CadModel& asbuilt, const RayCaster& asbuilt_scene,
                            const TextureEvalOptions& options = {});

TextureEvalReport EvaluateTexture(const Site& site, const CadModel& asbuilt, const RayCaster& asbuilt_scene,
                                  const TruthViews& truth, const TexturedModel& model,
                                  const TextureEvalOptions& options = {});

}  // namespace plumbline
