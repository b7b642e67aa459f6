// Ortho texturing of the tiny site against the as-built truth: renders of the textured facade from
// novel viewpoints against the generator's renders of the as-built scene, holes, texel coverage.
#include "plumbline/texture/texture.hpp"

#include <gtest/gtest.h>

#include "../common/registered_site.hpp"
#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/synth/building.hpp"

namespace plumbline {
namespace {

// Measured on the tiny site with 4 novel views (docs/texture.md: 24.91 dB, SSIM 0.732 with the
// window openings and the view alignment; 24.42 / 0.716 without), less a margin. The hard-seam
// mosaic or a pose off by a few pixels falls below these.
constexpr double kTinyPsnrFloorDb = 23.5;
constexpr double kTinySsimFloor = 0.68;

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
    if (name.find("IfcSlab") != std::string::npos && std::abs(p.outward_normal.y()) > 0.999)
      ++slab_faces;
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
  // The planes and charts first, in FindTexturePlanes' order; the window openings' charts follow.
  ASSERT_GE(model->planes.size(), planes->size());
  for (size_t i = 0; i < planes->size(); ++i)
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
  const TextureEvalReport q =
      EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *model, eval);
  // Coverage against the truth (true poses, as-built scene): no holes where a keyframe looks.
  EXPECT_GT(q.truth_seen_texels, 10000);
  EXPECT_GT(q.texel_coverage, 0.995);
  EXPECT_LT(q.facade_hole_fraction, 0.01);
  // Measured on this site: see docs/texture.md; thresholds are those minus a margin.
  EXPECT_GT(q.mean_psnr_db, kTinyPsnrFloorDb);
  EXPECT_GT(q.mean_ssim, kTinySsimFloor);
  for (const auto& v : q.views) EXPECT_GT(v.facade_pixels, 1000);
}

// How many scored facade pixels the as-built shows as `name` ("frame off plane").
std::int64_t ClassPixels(const TextureEvalReport& q, const std::string& name) {
  for (const PsnrClass& c : q.classes)
    if (c.name == name) return c.pixels;
  return 0;
}

TEST(OrthoTexture, OpensTheWindowsWhereTheyWereBuilt) {
  // Every CAD window on the filmed wall is found in the wall's texture where it was built (the
  // tiny site's are 18 cm wider than designed), cut out of the wall's quad inside its frame and
  // modelled as glass at the CAD's recess plus four reveals, each seen through the opening.
  TextureReport report;
  auto model = TextureRegion(*Tiny().db, TinyOptions(TextureMethod::kOrtho), &report);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const auto& config = Tiny().site.config;
  const auto& windows = Tiny().site.windows;
  ASSERT_FALSE(windows.empty());
  std::string closed;
  for (const auto& m : report.window_messages) closed += m + "\n";
  EXPECT_GT(report.windows_considered, 0);
  EXPECT_EQ(report.windows_opened, report.windows_considered) << closed;
  int holes = 0, glass = 0, reveals = 0;
  for (const TexturedPlane& p : model->planes) {
    const Rigid3d plane_from_cad = p.plane.cad_from_plane.inverse();
    for (const Eigen::AlignedBox2d& hole : p.plane.holes) {
      ++holes;
      // The nearest as-built window, in this plane's frame, less its frame: the glass opening.
      const Eigen::Vector3d centre =
          p.plane.cad_from_plane * Eigen::Vector3d(hole.center().x(), hole.center().y(), 0);
      const SiteWindowTruth* truth = nullptr;
      double nearest = 1e300;
      for (const auto& w : windows) {
        const Eigen::Vector3d c = 0.25 * (w.asbuilt_corners[0] + w.asbuilt_corners[1] +
                                          w.asbuilt_corners[2] + w.asbuilt_corners[3]);
        if ((c - centre).norm() < nearest) nearest = (c - centre).norm(), truth = &w;
      }
      ASSERT_NE(truth, nullptr);
      Eigen::AlignedBox2d built, designed;
      for (int c = 0; c < 4; ++c) {
        built.extend((plane_from_cad * truth->asbuilt_corners[c]).head<2>());
        designed.extend((plane_from_cad * truth->design_corners[c]).head<2>());
      }
      const Eigen::Vector2d inset = Eigen::Vector2d::Constant(config.frame_width_m);
      // Measured: 3.8 mm RMS, 6.6 mm worst over the 16 edges (2 cm texels). The design's edges
      // are 9 cm away on the sides: a hole cut at the design outline fails this.
      for (int a = 0; a < 2; ++a) {
        EXPECT_NEAR(hole.min()[a], built.min()[a] + inset[a], 0.01)
            << truth->element << " axis " << a;
        EXPECT_NEAR(hole.max()[a], built.max()[a] - inset[a], 0.01)
            << truth->element << " axis " << a;
      }
      EXPECT_GT(std::abs(hole.min().x() - (designed.min().x() + config.frame_width_m)), 0.05);
    }
    const std::string name = p.plane.ChartName();
    if (name.rfind("window_", 0) != 0) continue;
    ASSERT_TRUE(p.plane.through.has_value()) << name;
    const Rigid3d host_from_cad = p.plane.through->host_cad_from_plane.inverse();
    if (name.size() > 6 && name.substr(name.size() - 6) == "_glass") {
      ++glass;
      // Parallel to the wall, at the recess the CAD gives (measured from the fitted plane, which
      // lies within a few millimetres of the CAD's wall face).
      EXPECT_NEAR((host_from_cad * p.plane.cad_from_plane.translation).z(), config.glass_recess_m,
                  3e-3)
          << name;
    } else {
      ++reveals;
      EXPECT_NEAR(std::min(p.plane.width_m, p.plane.height_m), config.glass_recess_m, 3e-3) << name;
    }
    // Every chart of the box faces into it: towards the opening's centre at half depth.
    const Eigen::AlignedBox2d& rect = p.plane.through->rect;
    const Eigen::Vector3d box_centre =
        p.plane.through->host_cad_from_plane *
        Eigen::Vector3d(rect.center().x(), rect.center().y(), 0.5 * config.glass_recess_m);
    const Eigen::Vector3d chart_centre =
        p.plane.cad_from_plane * Eigen::Vector3d(0.5 * p.plane.width_m, 0.5 * p.plane.height_m, 0);
    EXPECT_GT((box_centre - chart_centre).dot(p.plane.outward_normal), 0.02) << name;
  }
  EXPECT_EQ(holes, report.windows_opened);
  EXPECT_EQ(glass, holes);
  // The box is closed: four reveals each, also those no keyframe looks at (left untextured).
  EXPECT_EQ(reveals, 4 * holes);

  // From novel views the opened windows beat the flat wall: the reveals the flat wall showed at
  // the wrong place (frame off plane) are now mostly on their own quads, and the PSNR rises
  // (measured 24.82 against 24.42 dB over 4 views).
  TextureOptions flat = TinyOptions(TextureMethod::kOrtho);
  flat.window_openings = false;
  TextureReport flat_report;
  auto closed_model = TextureRegion(*Tiny().db, flat, &flat_report);
  ASSERT_TRUE(closed_model.ok());
  EXPECT_EQ(flat_report.windows_opened, 0);
  for (const TexturedPlane& p : closed_model->planes) {
    EXPECT_TRUE(p.plane.holes.empty());
    EXPECT_FALSE(p.plane.through.has_value());
  }
  TextureEvalOptions eval;
  eval.views = 4;
  const TruthViews truth = RenderTruthViews(Tiny().site, *Tiny().asbuilt_scene, eval);
  const auto open_q =
      EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *model, eval);
  const auto flat_q = EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth,
                                      *closed_model, eval);
  EXPECT_GT(open_q.mean_psnr_db, flat_q.mean_psnr_db + 0.2);
  EXPECT_LT(ClassPixels(open_q, "frame off plane"), ClassPixels(flat_q, "frame off plane") / 2);
  EXPECT_LT(open_q.facade_hole_fraction, 0.01);
}

TEST(OrthoTexture, StopsWhenCancelled) {
  // The window's Cancel: polled between planes and during the view alignment, the run stops
  // with an error and no model.
  TextureOptions options = TinyOptions(TextureMethod::kOrtho);
  int polls = 0;
  options.cancelled = [&polls] { return ++polls > 0; };
  TextureReport report;
  auto model = TextureRegion(*Tiny().db, options, &report);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.error().message, "texturing cancelled");
  EXPECT_FALSE(report.success);
  EXPECT_EQ(polls, 1);  // in the alignment, before any plane
  EXPECT_TRUE(report.planes.empty());
  // Without the alignment, cancelled at the second poll: the first batch of planes was done (small
  // charts are textured side by side, at most 16 between two polls), not all of them.
  options.align_views = false;
  polls = 0;
  options.cancelled = [&polls] { return ++polls > 1; };
  model = TextureRegion(*Tiny().db, options, &report);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.error().message, "texturing cancelled");
  EXPECT_EQ(polls, 2);
  EXPECT_GE(report.planes.size(), 1u);
  EXPECT_LE(report.planes.size(), 16u);
  auto planes = FindTexturePlanes(*Tiny().db, options.region);
  ASSERT_TRUE(planes.ok());
  EXPECT_LT(report.planes.size(), planes->size());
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
  const auto qb =
      EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *blended, eval);
  const auto qr =
      EvaluateTexture(Tiny().site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *raw, eval);
  EXPECT_GT(qb.mean_psnr_db, qr.mean_psnr_db - 0.3);
}

TEST(OrthoTexture, ReferenceTexturesBoundTheMethod) {
  // The truth's own colours on the same planes (no registration, resampling or JPEG error) score
  // above the method from the same novel views, and the view-dependent one (the best keyframe's
  // view of each texel) is what the planes could show at best; both stay below a perfect score
  // because the planes cannot show the recessed glass, reveals and proud sides. The windows stay
  // closed here (flat walls), so that the glass and the reveals are off-plane classes.
  TextureOptions flat = TinyOptions(TextureMethod::kOrtho);
  flat.window_openings = false;
  auto model = TextureRegion(*Tiny().db, flat);
  ASSERT_TRUE(model.ok());
  TextureEvalOptions eval;
  eval.views = 3;
  const auto& site = Tiny().site;
  const TruthViews truth = RenderTruthViews(site, *Tiny().asbuilt_scene, eval);
  const auto reference = RenderReferenceTexture(*model, site, *Tiny().asbuilt_scene,
                                                ReferenceTexture::kBestKeyframe, 2);
  EXPECT_EQ(reference.atlas_mask, model->atlas_mask);
  const auto q = EvaluateTexture(site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, *model, eval);
  const auto r =
      EvaluateTexture(site, Tiny().asbuilt, *Tiny().asbuilt_scene, truth, reference, eval);
  EXPECT_GT(r.pooled_psnr_db, q.pooled_psnr_db);
  EXPECT_LT(r.pooled_psnr_db, 40);
  // The classes split every scored pixel; off-plane surfaces are the worst.
  ASSERT_FALSE(r.classes.empty());
  double worst_off = 99, best_on = 0;
  for (const auto& c : r.classes) {
    if (c.pixels < 1000) continue;
    if (c.name.find("off plane") != std::string::npos)
      worst_off = std::min(worst_off, c.psnr_db);
    else
      best_on = std::max(best_on, c.psnr_db);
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
    if (p.ok)
      EXPECT_GT(p.textured_texels, 0) << p.message;
    else
      EXPECT_EQ(p.textured_texels, 0) << p.message;
  }
  // Coverage() clamps each plane at 1: the paper method's holes must show as less.
  EXPECT_GT(report.Coverage(), 0.0);
  EXPECT_LT(report.Coverage(), 1.0);
}

}  // namespace
}  // namespace plumbline
