// One plane's texture as the methods produce it, before atlas packing. Private to src/texture/.
#pragma once

#include <opencv2/core.hpp>

#include "image_cache.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline::texture_detail {

struct PlaneTexture {
  cv::Mat bgr;   // CV_8UC3, height_px x width_px; texel (i, j) is centred on plane
                 // ((i + 0.5) s, (j + 0.5) s) for texel size s
  cv::Mat mask;  // CV_8U, 255 where textured
  PlaneTextureReport report;
};

// TextureRegion's error when TextureOptions::cancelled stops it.
inline constexpr const char* kCancelledMessage = "texturing cancelled";

inline int TexelsAlong(double length_m, double texel_m) {
  return std::max(1, static_cast<int>(std::ceil(length_m / texel_m - 1e-9)));
}

struct ViewCorrections;  // view_alignment.hpp

// The default method (texture.hpp): per-texel best view, occlusion-aware, multi-band seams.
// Colours are sampled at the projected pixel plus the keyframe's correction (AlignViews) when
// corrections are given. Errors: an unreadable keyframe image.
Result<PlaneTexture> OrthoTexture(const SpatialDatabase& db, const TexturePlane& plane,
                                  const TextureOptions& options, KeyframeImageCache& images,
                                  const ViewCorrections* corrections = nullptr);

// The paper's method: every n-th keyframe stitched (cv::Stitcher, SCANS) and the mosaic mapped to
// the plane by a homography. A stitcher failure is a report (ok = false, message), not an error.
Result<PlaneTexture> PaperTexture(const SpatialDatabase& db, const TexturePlane& plane,
                                  const TextureOptions& options, KeyframeImageCache& images);

// Counts, on every stride-th texel in both directions (scaled back to all texels), the texels
// some candidate keyframe sees unoccluded and, of those, the ones `textured` (CV_8U) marks.
void CountSeenTexels(const SpatialDatabase& db, const TexturePlane& plane,
                     const TextureOptions& options, const cv::Mat& textured, int stride,
                     std::int64_t* seen, std::int64_t* textured_seen);

// Fills the holes of a BGR image from its valid pixels by push-pull (mask-weighted pyramid down,
// then holes take the coarser level): smooth context for the blender, never shown as texture.
cv::Mat FillHoles(const cv::Mat& bgr, const cv::Mat& mask);

}  // namespace plumbline::texture_detail
