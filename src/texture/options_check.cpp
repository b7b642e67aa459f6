// Options::Check() of the texture module. Each refuses only what texturing cannot use; the
// special values the header documents (0 threads = all, 0 bands = hard seams, -1 megapixels =
// full size) stay valid.
#include "plumbline/texture/texture.hpp"
#include "plumbline/texture/texture_region.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status RegionOptions::Check() const {
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (elements[i].empty()) return Error{"elements[" + std::to_string(i) + "] must not be empty"};
  return rule::FirstError({
      rule::NotNegative("max_distance_m", max_distance_m),
      rule::InRange("max_angle_deg", max_angle_deg, 0, 90),
      rule::NotNegative("min_face_area_m2", min_face_area_m2),
      // The grid includes the rectangle's corners.
      rule::CountAtLeast("frustum_samples_per_side", frustum_samples_per_side, 2),
      rule::Positive("cad_face_grid_m", cad_face_grid_m),
      rule::InRange("cad_face_max_view_angle_deg", cad_face_max_view_angle_deg, 0, 90),
      rule::NotNegative("cad_face_occlusion_margin_m", cad_face_occlusion_margin_m),
      rule::NotNegative("cad_face_min_width_m", cad_face_min_width_m),
      rule::CountAtLeast("cad_face_max_grid_cells", cad_face_max_grid_cells, 1),
  });
}

Status TextureOptions::Check() const {
  if (method != TextureMethod::kOrtho && method != TextureMethod::kPaper)
    return rule::Bad("method", "ortho or paper", std::to_string(static_cast<int>(method)));
  // cv::Stitcher's compositing resolution: megapixels, or -1 for the images' own.
  if (!(paper_compose_megapix > 0 || paper_compose_megapix == -1))
    return rule::Bad("paper_compose_megapix", "> 0, or -1 for full size",
                     rule::Shown(paper_compose_megapix));
  return rule::FirstError({
      rule::Within("region", region.Check()),
      rule::Positive("texel_size_m", texel_size_m),
      rule::CountAtLeast("threads", threads, 0),
      rule::NotNegative("occlusion_margin_m", occlusion_margin_m),
      // Negative: a band that far outside the image counts too.
      rule::Finite("image_margin_px", image_margin_px),
      rule::InRange("max_view_angle_deg", max_view_angle_deg, 0, 90),
      rule::InRange("cad_face_grazing_angle_deg", cad_face_grazing_angle_deg, 0, 90),
      rule::NotNegative("proud_reach_m", proud_reach_m),
      rule::CountAtLeast("blend_bands", blend_bands, 0),
      rule::CountAtLeast("texel_samples", texel_samples, 1),
      rule::NotNegative("align_min_plane_area_m2", align_min_plane_area_m2),
      rule::Positive("align_patch_m", align_patch_m),
      rule::CountAtLeast("align_partners", align_partners, 0),
      rule::CountAtLeast("align_patches_per_pair", align_patches_per_pair, 1),
      rule::InRange("align_max_view_angle_deg", align_max_view_angle_deg, 0, 90),
      rule::CountAtLeast("align_iterations", align_iterations, 0),
      rule::CountAtLeast("image_cache_bytes", image_cache_bytes, 0),
      rule::CountAtLeast("paper_stride", paper_stride, 1),
      rule::Fraction("paper_min_visible", paper_min_visible),
      rule::NotNegative("paper_confidence", paper_confidence),
      rule::NotNegative("window_search_m", window_search_m),
      rule::NotNegative("window_min_step", window_min_step),
      rule::CountAtLeast("atlas_padding_px", atlas_padding_px, 0),
      rule::CountAtLeast("max_atlas_px", max_atlas_px, 1),
  });
}

}  // namespace plumbline
