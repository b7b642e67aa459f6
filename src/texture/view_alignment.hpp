// Photometric per-keyframe alignment for the ortho texture (TextureOptions::align_views,
// docs/texture.md "View alignment"). Private to src/texture/.
//
// Model: keyframe k's texels are sampled at Project(cam_from_cad_k * p) + correction_k(pixel),
// where correction_k is a shift in the distorted image (pixels), plus optionally a roll and scale
// about the principal point. Estimated from pairs of overlapping keyframes orthorectified onto the
// large fitted planes: if O_k(x) is view k's image resampled at plane point x, the registration
// error e_k (true pixel minus registered pixel) makes O_k(x) ~ C(x - J_k^-1 (e_k - correction_k))
// for the facade's colour C and J_k = d pixel / d plane point, so the measured shift s with
// O_u(x) ~ O_v(x + s) gives J_v^-1 e_v - J_u^-1 e_u = s (+ the corrections applied when measuring).
// All measurements of all planes are solved together by least squares (Zhou & Koltun 2014, colour
// map optimisation, restricted to image-space corrections; global alignment of mosaics).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "image_cache.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline::texture_detail {

// One keyframe's image-space correction, added to the distorted pixel a point projects to.
struct ViewCorrection {
  Eigen::Vector2d shift_px = Eigen::Vector2d::Zero();  // at the principal point
  double scale_px = 0, roll_px = 0;  // px per unit of normalised radius: (s -r; r s) (px - c) / f
  Eigen::Vector2d principal_px = Eigen::Vector2d::Zero();
  double focal_px = 1;

  Eigen::Vector2d At(const Eigen::Vector2d& px) const {
    const Eigen::Vector2d q = (px - principal_px) / focal_px;
    return shift_px +
           Eigen::Vector2d(scale_px * q.x() - roll_px * q.y(), roll_px * q.x() + scale_px * q.y());
  }
};

// Per keyframe (index into map.keyframes); keyframes without an estimate have zero corrections.
struct ViewCorrections {
  std::vector<ViewCorrection> keyframes;
};

// Estimates the corrections from the planes with plane >= 0 and at least
// options.align_min_plane_area_m2 of rectangle. Fills *report (ran, counts, statistics, seconds).
// A keyframe image that cannot be read leaves its pairs out (report->unreadable_images names it).
// Errors: "texturing cancelled" when options.cancelled says so.
Result<ViewCorrections> AlignViews(const SpatialDatabase& db,
                                   const std::vector<TexturePlane>& planes,
                                   const TextureOptions& options, KeyframeImageCache& images,
                                   ViewAlignmentReport* report);

}  // namespace plumbline::texture_detail
