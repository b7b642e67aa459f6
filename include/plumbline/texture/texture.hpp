// The photo-textured as-built model (paper section 5.6): every plane of the inspection region gets
// a texture from the registered keyframes, and all textures are packed into one atlas.
//
// Two methods:
//  - "ortho" (default): per plane a texel grid; each texel is projected into every candidate
//    keyframe through its registered pose and lens distortion, tested for occlusion against the CAD
//    model (Embree), and taken from the view with the best resolution and viewing angle; the seams
//    between views are blended with multi-band blending (cv::detail::MultiBandBlender).
//  - "paper": the paper's approach, every 10th keyframe seeing the plane stitched by cv::Stitcher
//    (SCANS mode) and the mosaic mapped onto the plane rectangle by a homography fitted to feature
//    matches between the mosaic and the stitched keyframes, whose pixels the poses put on the plane.
//
// Like a Ceres solve: Options in, a Report out (success, per-plane counts, timing, a message); a
// progress callback lets a window show a bar while this runs on a worker thread.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/texture/texture_region.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

enum class TextureMethod { kOrtho, kPaper };
// "ortho" / "paper"; ParseTextureMethod returns false for anything else.
const char* TextureMethodName(TextureMethod method);
bool ParseTextureMethod(const std::string& name, TextureMethod* method);

// Called from the calling thread as work progresses: stage ("planes", "ortho", "stitch", "atlas"),
// items done, items in the stage.
using TextureProgressFn = std::function<void(const std::string& stage, int done, int total)>;

struct TextureOptions {
  TextureMethod method = TextureMethod::kOrtho;
  RegionOptions region;
  double texel_size_m = 0.01;  // texture resolution on the facade
  int threads = 0;             // 0 = all hardware threads
  TextureProgressFn progress;

  // Ortho.
  // The occlusion ray from the camera stops this short of the texel: the model is the design,
  // within a few centimetres of the built facade, and must not hide the facade itself.
  double occlusion_margin_m = 0.03;
  double image_margin_px = 1.0;    // texels must project this far inside the image
  double max_view_angle_deg = 80;  // views more oblique than this are not used
  // On a CAD face chart (RegionOptions::cad_face_charts), a texel no view sees within
  // max_view_angle_deg takes the best view up to this angle (column sides are filmed edge-on).
  double cad_face_grazing_angle_deg = 87;
  // A texel hidden from every view by a CAD element standing at most this far proud of the plane
  // (a slab edge, a column without a fitted plane) shows that element's front face; 0 = a hole.
  double proud_reach_m = 0.6;
  int blend_bands = 5;             // multi-band levels (blur of 2^bands texels); 0 = hard seams
  // Each texel is the mean of texel_samples^2 bilinear samples over its square (a box prefilter);
  // 1 = one bilinear sample at its centre. On the paper site 2 gains 0.04 dB for 30% more time
  // (docs/texture.md): the keyframes' pixels are already about a texel, so the default is 1.
  int texel_samples = 1;
  // Decoded keyframes are kept across planes up to this many bytes (one 1920x1080 image: 6 MB).
  std::int64_t image_cache_bytes = std::int64_t{2} << 30;

  // Paper.
  int paper_stride = 10;                // every n-th keyframe of the plane (paper section 5.6)
  double paper_min_visible = 0.25;      // fraction of the plane a keyframe must see to count
  double paper_confidence = 0.3;        // cv::Stitcher pano confidence threshold (its default: 1)
  double paper_compose_megapix = -1;    // cv::Stitcher compositing resolution; -1 = full size

  // The atlas: charts are this many texels apart (edge texels repeated into the gap so that
  // bilinear filtering and mip-maps do not bleed), and neither side may exceed max_atlas_px.
  int atlas_padding_px = 4;
  int max_atlas_px = 16384;
};

// One plane's outcome.
struct PlaneTextureReport {
  int plane = -1;  // index into ProjectData::planes
  int width_px = 0, height_px = 0;
  int candidate_views = 0;  // keyframes past the frustum test
  int views_used = 0;       // keyframes that gave texels (ortho) or were stitched (paper)
  std::int64_t texels = 0;
  std::int64_t seen_texels = 0;      // seen unoccluded by at least one candidate keyframe
  std::int64_t textured_texels = 0;  // that received colour
  bool ok = true;
  std::string message;  // why a plane got no texture (the stitcher's status, ...)
  double seconds = 0;
};

struct TextureReport {
  bool success = false;  // a model was produced (planes may still have failed: see planes[i].ok)
  std::string message;
  TextureMethod method = TextureMethod::kOrtho;
  std::vector<PlaneTextureReport> planes;
  int atlas_width = 0, atlas_height = 0;
  double seconds = 0;
  // Textured texels over seen texels, all planes together (1 when nothing was seen).
  double Coverage() const;
};

// One textured plane: where its chart lies in the atlas.
struct TexturedPlane {
  TexturePlane plane;
  int atlas_x = 0, atlas_y = 0;      // chart top-left in the atlas, pixels
  int width_px = 0, height_px = 0;   // chart size: texel (i, j) covers plane x in [i, i+1) * texel
  // Texture coordinates (glTF convention: origin at the atlas' top-left, v downwards) of the
  // rectangle's corners, in CornersInCad() order, at the chart's outer texel edges.
  std::array<Eigen::Vector2d, 4> uv;
};

// The textured model: quads in the CAD frame and one RGB atlas.
struct TexturedModel {
  double texel_size_m = 0;
  int atlas_width = 0, atlas_height = 0;
  std::vector<std::uint8_t> atlas_rgb;   // row-major, 3 bytes per pixel, R G B
  std::vector<std::uint8_t> atlas_mask;  // 255 where a texel received colour, 0 for holes and gaps
  std::vector<TexturedPlane> planes;
};

// Textures the region. Errors are the region's (FindTexturePlanes) and unreadable keyframe images;
// a plane the method cannot texture (the stitcher fails) is reported in report->planes and left
// untextured (grey) in the model.
Result<TexturedModel> TextureRegion(const SpatialDatabase& db, const TextureOptions& options = {},
                                    TextureReport* report = nullptr);

}  // namespace plumbline
