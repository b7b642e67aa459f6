// The texturing options check themselves, and TextureRegion refuses options that fail.
#include <gtest/gtest.h>

#include "../common/option_check_cases.hpp"
#include "../common/registered_site.hpp"
#include "plumbline/texture/texture.hpp"
#include "plumbline/texture/texture_region.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(TextureOptionsCheck, DefaultsAndDocumentedSpecialValuesPass) {
  EXPECT_EQ(CheckMessage(RegionOptions{}), "");
  EXPECT_EQ(CheckMessage(TextureOptions{}), "");
  TextureOptions o;
  o.method = TextureMethod::kPaper;
  o.blend_bands = 0;              // hard seams
  o.paper_compose_megapix = 0.6;  // or -1, the default: full size
  o.image_margin_px = -2;         // a band outside the image counts
  o.region.elements = {"IfcWallStandardCase_S"};
  EXPECT_EQ(CheckMessage(o), "");
}

TEST(TextureOptionsCheck, TheMessageNamesTheFieldAndTheValue) {
  TextureOptions o;
  o.texel_size_m = -0.01;
  EXPECT_EQ(CheckMessage(o), "texel_size_m must be > 0 (got -0.01)");
  o = {};
  o.region.cad_face_grid_m = 0;
  EXPECT_EQ(CheckMessage(o), "region.cad_face_grid_m must be > 0 (got 0)");
  o = {};
  o.region.elements = {"IfcWindow_S", ""};
  EXPECT_EQ(CheckMessage(o), "region.elements[1] must not be empty");
  o = {};
  o.paper_compose_megapix = 0;
  EXPECT_EQ(CheckMessage(o), "paper_compose_megapix must be > 0, or -1 for full size (got 0)");
}

TEST(TextureOptionsCheck, EachRuleRefusesABadValue) {
  ExpectEachRefused<RegionOptions>({
      {[](auto& o) { o.max_distance_m = -0.05; }, "max_distance_m"},
      {[](auto& o) { o.max_angle_deg = 91; }, "max_angle_deg"},
      {[](auto& o) { o.min_face_area_m2 = kNan; }, "min_face_area_m2"},
      {[](auto& o) { o.frustum_samples_per_side = 1; }, "frustum_samples_per_side"},
      {[](auto& o) { o.cad_face_grid_m = kInf; }, "cad_face_grid_m"},
      {[](auto& o) { o.cad_face_max_view_angle_deg = -1; }, "cad_face_max_view_angle_deg"},
      {[](auto& o) { o.cad_face_occlusion_margin_m = -0.01; }, "cad_face_occlusion_margin_m"},
      {[](auto& o) { o.cad_face_min_width_m = -0.05; }, "cad_face_min_width_m"},
      {[](auto& o) { o.cad_face_max_grid_cells = 0; }, "cad_face_max_grid_cells"},
  });
  ExpectEachRefused<TextureOptions>({
      {[](auto& o) { o.method = static_cast<TextureMethod>(7); }, "method"},
      {[](auto& o) { o.texel_size_m = kNan; }, "texel_size_m"},
      {[](auto& o) { o.threads = -1; }, "threads"},
      {[](auto& o) { o.occlusion_margin_m = -0.03; }, "occlusion_margin_m"},
      {[](auto& o) { o.image_margin_px = kInf; }, "image_margin_px"},
      {[](auto& o) { o.max_view_angle_deg = 100; }, "max_view_angle_deg"},
      {[](auto& o) { o.cad_face_grazing_angle_deg = 91; }, "cad_face_grazing_angle_deg"},
      {[](auto& o) { o.proud_reach_m = -0.6; }, "proud_reach_m"},
      {[](auto& o) { o.blend_bands = -1; }, "blend_bands"},
      {[](auto& o) { o.texel_samples = 0; }, "texel_samples"},
      {[](auto& o) { o.align_min_plane_area_m2 = -4; }, "align_min_plane_area_m2"},
      {[](auto& o) { o.align_patch_m = 0; }, "align_patch_m"},
      {[](auto& o) { o.align_partners = -1; }, "align_partners"},
      {[](auto& o) { o.align_patches_per_pair = 0; }, "align_patches_per_pair"},
      {[](auto& o) { o.align_max_view_angle_deg = kNan; }, "align_max_view_angle_deg"},
      {[](auto& o) { o.align_iterations = -1; }, "align_iterations"},
      {[](auto& o) { o.image_cache_bytes = -1; }, "image_cache_bytes"},
      {[](auto& o) { o.paper_stride = 0; }, "paper_stride"},
      {[](auto& o) { o.paper_min_visible = 1.25; }, "paper_min_visible"},
      {[](auto& o) { o.paper_confidence = -0.3; }, "paper_confidence"},
      {[](auto& o) { o.paper_compose_megapix = -2; }, "paper_compose_megapix"},
      {[](auto& o) { o.window_search_m = -0.2; }, "window_search_m"},
      {[](auto& o) { o.window_min_step = kInf; }, "window_min_step"},
      {[](auto& o) { o.atlas_padding_px = -4; }, "atlas_padding_px"},
      {[](auto& o) { o.max_atlas_px = 0; }, "max_atlas_px"},
      {[](auto& o) { o.region.max_angle_deg = kNan; }, "region.max_angle_deg"},
  });
}

TEST(TextureOptionsCheck, TextureRegionRefusesBadOptionsBeforeAnyWork) {
  // This project has no planes: an accepted option would fail later with "run plumbline planes".
  auto site = testing::RegisterSite(TINY_SITE, /*fit_planes=*/false);
  TextureOptions options;
  options.texel_size_m = 0;
  TextureReport report;
  auto model = TextureRegion(*site->db, options, &report);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.error().message, "texel_size_m must be > 0 (got 0)");
  EXPECT_FALSE(report.success);
  EXPECT_EQ(report.message, model.error().message);

  RegionOptions region;
  region.max_distance_m = -1;
  auto planes = FindTexturePlanes(*site->db, region);
  ASSERT_FALSE(planes.ok());
  EXPECT_EQ(planes.error().message, "max_distance_m must be >= 0 (got -1)");
}

}  // namespace
}  // namespace plumbline
