// Ortho texturing of the tiny site against the as-built truth: renders of the textured facade from
// novel viewpoints against the generator's renders of the as-built scene, holes, texel coverage.
#include "plumbline/texture/texture.hpp"

#include <gtest/gtest.h>

#include "../common/registered_site.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/texture/texture_eval.hpp"

namespace plumbline {
namespace {

// Measured on the tiny site with 4 novel views (docs/texture.md: 23.0 dB, SSIM 0.657), less a
// margin. The hard-seam mosaic or a pose off by a few pixels falls below these.
constexpr double kTinyPsnrFloorDb = 21.5;
constexpr double kTinySsimFloor = 0.60;

// The tiny site registered and planes fitted once for every test here.
testing::RegisteredSite& Tiny() {
  static std::unique_ptr<testing::RegisteredSite> site = [] {
    auto s = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
    RemapToSynthMaterials(s->asbuilt);  // the renderer shades by SynthMaterial index
    return s;
  }();
  return *site;
}

TextureOptions TinyOptions(TextureMethod method) {
  TextureOptions o;
  o.method = method;
  o.texel_size_m = 0.02;  // the tiny site's keyframes give 55-85 px per metre
  return o;
}

TEST(OrthoTexture, FindsTheFilmedFacadePlanes) {
  auto planes = FindTexturePlanes(*Tiny().db);
  ASSERT_TRUE(planes.ok()) << planes.error().message;
  // The drone films the south facade (z = 0, normal +z): its wall plane is the largest, about
  // the building's width by its height, bounded by the CAD faces on it.
  const TexturePlane& wall = planes->front();
  EXPECT_GT(wall.outward_normal.z(), 0.999);
  EXPECT_NEAR(wall.cad_from_plane.translation.z(), 0.0, 0.01);
  const auto& config = Tiny().site.config;
  EXPECT_NEAR(wall.width_m, config.bays * config.bay_width_m, 1.0);
  EXPECT_NEAR(wall.height_m, config.storeys * config.storey_height_m, 0.6);
  EXPECT_FALSE(wall.keyframes.empty());
  for (const auto& p : *planes)
    if (p.plane >= 0) {
      EXPECT_GT(p.outward_normal.z(), 0.99) << "only the south side is filmed";
    }
}

TEST(OrthoTexture, ChartsTheSidesOfColumnsAndSlabs) {
  // The columns' sides and the slabs' tops and bottoms lie on no fitted plane; the drone sees them
  // obliquely, so each gets a CAD face chart cut to the part in front of the wall: a column side
  // is column_proud_m wide (5 cm grid) and about a storey or more high.
  const CadModel& cad = Tiny().db->cad();
  const auto& config = Tiny().site.config;
  auto planes = FindTexturePlanes(*Tiny().db);
  ASSERT_TRUE(planes.ok()) << planes.error().message;
  int column_sides = 0, slab_faces = 0, fitted = 0;
  for (const auto& p : *planes) {
    if (p.plane >= 0) {
      ++fitted;
      EXPECT_EQ(p.cad_face, -1);
      continue;
    }
    EXPECT_GE(p.cad_face, 0);
    ASSERT_EQ(p.elements.size(), 1u);
    EXPECT_FALSE(p.keyframes.empty());
    const std::string& name = cad.elements[p.elements[0]].name;
    if (name.find("IfcColumn") != std::string::npos && std::abs(p.outward_normal.x()) > 0.999) {
      ++column_sides;
      EXPECT_NEAR(p.width_m, config.column_proud_m, 0.051) << name;
      EXPECT_GT(p.height_m, config.storey_height_m) << name;
      // In front of the south wall (z = 0, outward +z), not inside it.
      for (const auto& c : p.CornersInCad()) EXPECT_GT(c.z(), -0.01) << name;
    }
    if (name.find("IfcSlab") != std::string::npos && std::abs(p.outward_normal.y()) > 0.999) ++slab_faces;
  }
  EXPECT_GE(column_sides, 2);
  EXPECT_GE(slab_faces, 1);
  // Off: the fitted planes alone.
  RegionOptions off;
  off.cad_face_charts = false;
  auto plain = FindTexturePlanes(*Tiny().db, off);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(static_cast<int>(plain->size()), fitted);
  for (const auto& p : *plain) EXPECT_GE(p.plane, 0);
  // Texturing colours them: every face chart has textured texels, seen by some keyframe.
  TextureReport report;
  auto model = TextureRegion(*Tiny().db, TinyOptions(TextureMethod::kOrtho), &report);
  ASSERT_TRUE(model.ok()) << model.error().message;
  ASSERT_EQ(model->planes.size(), planes->size());
  for (size_t i = 0; i < model->planes.size(); ++i)
    if (model->planes[i].plane.plane < 0) {
      EXPECT_GT(report.planes[i].seen_texels, 0) << i;
    }
}

TEST(OrthoTexture, MatchesTheAsBuiltFromNovelViews) {
  TextureReport report;
  auto model = TextureRegion(*Tiny().db, TinyOptions(TextureMethod::kOrtho), &report);
  ASSERT_TRUE(model.ok()) << model.error().message;
  ASSERT_TRUE(report.success) << report.message;
  // Every texel some keyframe sees gets colour (the method's own count).
  EXPECT_DOUBLE_EQ(report.Coverage(), 1.0);
  TextureEvalOptions eval;
  eval.views = 4;
  const TruthViews truth = RenderTruthViews(Tiny().site, *Tiny().asbuilt_scene, eval);
  const TextureEvalReport q = EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *model, eval);
  // Coverage against the truth (true poses, as-built scene): no holes where a keyframe looks.
  EXPECT_GT(q.truth_seen_texels, 10000);
  EXPECT_GT(q.texel_coverage, 0.995);
  EXPECT_LT(q.facade_hole_fraction, 0.01);
  // Measured on this site: see docs/texture.md; thresholds are those minus a margin.
  EXPECT_GT(q.mean_psnr_db, kTinyPsnrFloorDb);
  EXPECT_GT(q.mean_ssim, kTinySsimFloor);
  for (const auto& v : q.views) EXPECT_GT(v.facade_pixels, 1000);
}

TEST(OrthoTexture, BlendingDoesNotLoseToHardSeams) {
  // Multi-band blending must not make the texture worse than the raw best-view mosaic.
  TextureOptions hard = TinyOptions(TextureMethod::kOrtho);
  hard.blend_bands = 0;
  auto blended = TextureRegion(*Tiny().db, TinyOptions(TextureMethod::kOrtho));
  auto raw = TextureRegion(*Tiny().db, hard);
  ASSERT_TRUE(blended.ok() && raw.ok());
  TextureEvalOptions eval;
  eval.views = 3;
  const TruthViews truth = RenderTruthViews(Tiny().site, *Tiny().asbuilt_scene, eval);
  const auto qb = EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *blended, eval);
  const auto qr = EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *raw, eval);
  EXPECT_GT(qb.mean_psnr_db, qr.mean_psnr_db - 0.3);
}

TEST(OrthoTexture, ReferenceTexturesBoundTheMethod) {
  // The truth's own colours on the same planes (no registration, resampling or JPEG error) score
  // above the method from the same novel views, and the view-dependent one (the best keyframe's
  // view of each texel) is what the planes could show at best; both stay below a perfect score
  // because the planes cannot show the recessed glass, reveals and proud sides.
  auto model = TextureRegion(*Tiny().db, TinyOptions(TextureMethod::kOrtho));
  ASSERT_TRUE(model.ok());
  TextureEvalOptions eval;
  eval.views = 3;
  const auto& site = Tiny().site;
  const TruthViews truth = RenderTruthViews(site, *Tiny().asbuilt_scene, eval);
  const auto reference =
      RenderReferenceTexture(*model, site, *Tiny().asbuilt_scene, ReferenceTexture::kBestKeyframe, 2);
  EXPECT_EQ(reference.atlas_mask, model->atlas_mask);
  const auto q = EvaluateTexture(site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *model, eval);
  const auto r = EvaluateTexture(site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, reference, eval);
  EXPECT_GT(r.pooled_psnr_db, q.pooled_psnr_db);
  EXPECT_LT(r.pooled_psnr_db, 40);
  // The classes split every scored pixel; off-plane surfaces are the worst.
  ASSERT_FALSE(r.classes.empty());
  double worst_off = 99, best_on = 0;
  for (const auto& c : r.classes) {
    if (c.pixels < 1000) continue;
    if (c.name.find("off plane") != std::string::npos) worst_off = std::min(worst_off, c.psnr_db);
    else best_on = std::max(best_on, c.psnr_db);
  }
  EXPECT_LT(worst_off, best_on);
}

TEST(PaperTexture, StitchesOrSaysWhyNot) {
  TextureReport report;
  auto model = TextureRegion(*Tiny().db, TinyOptions(TextureMethod::kPaper), &report);
  ASSERT_TRUE(model.ok()) << model.error().message;
  ASSERT_FALSE(report.planes.empty());
  for (const auto& p : report.planes) {
    EXPECT_FALSE(p.message.empty()) << "plane " << p.plane;
    if (p.ok) EXPECT_GT(p.textured_texels, 0) << p.message;
    else EXPECT_EQ(p.textured_texels, 0) << p.message;
  }
  // Coverage() clamps each plane at 1: the paper method's holes must show as less.
  EXPECT_GT(report.Coverage(), 0.0);
  EXPECT_LT(report.Coverage(), 1.0);
}

}  // namespace
}  // namespace plumbline
