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
//    matches between the mosaic and the stitched keyframes, whose pixels the poses put on the
//    plane.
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

// Called from the calling thread as work progresses: stage ("planes", "align", "ortho", "stitch",
// "windows", "atlas"), items done, items in the stage.
using TextureProgressFn = std::function<void(const std::string& stage, int done, int total)>;

struct TextureOptions {
  TextureMethod method = TextureMethod::kOrtho;
  RegionOptions region;
  double texel_size_m = 0.01;  // texture resolution on the facade
  int threads = 0;             // 0 = all hardware threads
  TextureProgressFn progress;
  // Polled from the calling thread between planes and stages; when it returns true texturing
  // stops and TextureRegion returns the error "texturing cancelled" (a window's Cancel button).
  std::function<bool()> cancelled;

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
  int blend_bands = 5;  // multi-band levels (blur of 2^bands texels); 0 = hard seams
  // Each texel is the mean of texel_samples^2 bilinear samples over its square (a box prefilter);
  // 1 = one bilinear sample at its centre. On the paper site 2 gains 0.04 dB for 30% more time
  // (docs/texture.md): the keyframes' pixels are already about a texel, so the default is 1.
  int texel_samples = 1;
  // Photometric view alignment (docs/texture.md "View alignment"; cf. Zhou & Koltun 2014, colour
  // map optimisation, reduced to an image-space correction per keyframe). The registered poses
  // carry the SLAM map's noise, a fraction of a pixel per keyframe, which steps and blurs the
  // mosaic where views meet. Before texturing, pairs of overlapping keyframes are orthorectified
  // into square patches of the large fitted planes (the walls), their shift on the facade is
  // measured (masked Lucas-Kanade with gain and bias), and one correction per keyframe (a pixel
  // shift; with align_similarity also roll and scale about the principal point) is solved for by
  // robust least squares with a weak prior towards zero (the registration is right on average).
  // Texels are then sampled at their projected pixel plus their keyframe's correction.
  bool align_views = true;
  double align_min_plane_area_m2 = 4;  // measured on the walls, not on column fronts or slab edges
  double align_patch_m = 1.28;         // patch side on the facade, sampled at half a texel
  // Each view is measured against its most-overlapping view in each direction on the facade
  // (right, down, left, up) and, up to this many in all, its next most-overlapping views (farther
  // away, larger angles: 5 and 8 measured worse than 3 on the paper site, docs/texture.md).
  int align_partners = 3;
  int align_patches_per_pair = 2;        // 1 measured worse, 3 no better
  double align_max_view_angle_deg = 60;  // obliquer views are too blurred on the facade to measure
  // Also roll and scale per keyframe (4 parameters, not 2). Fits the pair measurements better
  // (residual 0.02 instead of 0.19 px) but scored 0.2 dB lower on the paper site: off by default.
  bool align_similarity = false;
  int align_iterations = 0;  // re-measurements with the corrections applied (1 measured no better)
  // Decoded keyframes are kept across planes up to this many bytes (one 1920x1080 image: 6 MB).
  std::int64_t image_cache_bytes = std::int64_t{2} << 30;

  // Paper.
  int paper_stride = 10;              // every n-th keyframe of the plane (paper section 5.6)
  double paper_min_visible = 0.25;    // fraction of the plane a keyframe must see to count
  double paper_confidence = 0.3;      // cv::Stitcher pano confidence threshold (its default: 1)
  double paper_compose_megapix = -1;  // cv::Stitcher compositing resolution; -1 = full size

  // Window openings (ortho): each CAD window on a textured wall plane whose glass the CAD has is
  // found as built in the wall's texture (the frame's outer edges, searched this far around the
  // design outline, with at least this step in grey levels), and the opening inside its frame is
  // cut out of the wall's quad and modelled with the CAD's frame widths and glass depth: glass and
  // four reveals, each a chart seen only through the opening. A planar wall shows the reveals and
  // the recessed glass where the keyframe saw them, not where a novel view does (docs/texture.md).
  bool window_openings = true;
  double window_search_m = 0.2;
  double window_min_step = 20;

  // The atlas: charts are this many texels apart (edge texels repeated into the gap so that
  // bilinear filtering and mip-maps do not bleed), and neither side may exceed max_atlas_px.
  int atlas_padding_px = 4;
  int max_atlas_px = 16384;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// One plane's outcome.
struct PlaneTextureReport {
  std::string name;  // TexturePlane::ChartName: plane_<n>, face_<n>, window_<n>_<part>
  int plane = -1;    // index into ProjectData::planes; -1 for CAD face and window charts
  int width_px = 0, height_px = 0;
  int candidate_views = 0;  // keyframes past the frustum test
  int views_used = 0;       // keyframes that gave texels (ortho) or were stitched (paper)
  std::int64_t texels = 0;
  std::int64_t seen_texels = 0;      // seen unoccluded by at least one candidate keyframe
  std::int64_t textured_texels = 0;  // that received colour
  // False when the plane got no texture: the method could not texture it (the stitcher's
  // status, a refused mosaic), or texturing it failed (an unreadable keyframe image, an exception)
  // and the plane was refused, the others still textured; message says why.
  bool ok = true;
  std::string message;  // why a plane got no texture (the stitcher's status, ...)
  double seconds = 0;
  // Paper method: the mosaic's width and height in pixels, composed, and as predicted before
  // compositing by the stitcher's transforms and by the registered poses (0 where not reached).
  Eigen::Vector2d mosaic_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d mosaic_stitcher_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d mosaic_poses_px = Eigen::Vector2d::Zero();
};

// The photometric view alignment's outcome (TextureOptions::align_views).
struct ViewAlignmentReport {
  bool ran = false;
  int views_aligned = 0;     // keyframes with at least one accepted measurement
  int pairs_used = 0;        // keyframe pairs with at least one accepted patch
  int patches_measured = 0;  // patch measurements that converged (last pass)
  int patches_used = 0;      // of those, kept by the robust solve
  double median_shift_px = 0,
         max_shift_px = 0;     // |correction| at the principal point, aligned views
  double residual_rms_px = 0;  // kept measurements after the solve, image pixels
  double seconds = 0;
  struct View {
    int keyframe = -1;
    double dx_px = 0, dy_px = 0;  // correction at the principal point
    double scale_px = 0,
           roll_px = 0;  // similarity part (align_similarity): px at unit normalised radius
  };
  std::vector<View> views;  // the aligned keyframes
  // Keyframe images that could not be read (the error, naming the file): their pairs were left
  // out of the alignment.
  std::vector<std::string> unreadable_images;
};

struct TextureReport {
  bool success = false;  // a model was produced (planes may still have failed: see planes[i].ok)
  std::string message;
  TextureMethod method = TextureMethod::kOrtho;
  std::vector<PlaneTextureReport> planes;
  int atlas_width = 0, atlas_height = 0;
  // Window openings: CAD windows on the textured walls, and those found and opened.
  int windows_considered = 0, windows_opened = 0;
  std::vector<std::string> window_messages;  // per window left closed: why
  double seconds = 0;
  ViewAlignmentReport alignment;  // ortho with TextureOptions::align_views
  // Textured texels over seen texels, all planes together (1 when nothing was seen).
  double Coverage() const;
};

// One textured plane: where its chart lies in the atlas.
struct TexturedPlane {
  TexturePlane plane;
  int atlas_x = 0, atlas_y = 0;     // chart top-left in the atlas, pixels
  int width_px = 0, height_px = 0;  // chart size: texel (i, j) covers plane x in [i, i+1) * texel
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

// A chart's surface as triangles: its rectangle less its holes (TexturePlane::holes), cut into a
// grid at the holes' edges; each vertex has its CAD-frame position and texture coordinate, and the
// triangles wind counter-clockwise seen from outside (glTF's front face). Without holes: the two
// triangles (top-left, bottom-left, bottom-right) and (top-left, bottom-right, top-right).
struct ChartMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Eigen::Vector3i> triangles;
};
ChartMesh MeshOf(const TexturedPlane& plane);

// Textures the region. One plane (or window opening) failing does not fail the run: a plane the
// method cannot texture (the stitcher fails, its mosaic is implausible) and a plane whose
// texturing fails (an unreadable keyframe image, an exception) are reported in report->planes
// (ok = false, the plane and the reason in message) and left untextured (grey) in the model; a
// window opening that fails stays closed (report->window_messages). Errors, which fail the run:
// invalid options, the region's (FindTexturePlanes), cancellation, and every plane's texturing
// failing (nothing at all textured: the images folder is missing, say).
Result<TexturedModel> TextureRegion(const SpatialDatabase& db, const TextureOptions& options = {},
                                    TextureReport* report = nullptr);

}  // namespace plumbline
