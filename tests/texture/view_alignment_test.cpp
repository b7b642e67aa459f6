// Photometric view alignment (TextureOptions::align_views, src/texture/view_alignment.cpp) on the
// tiny site: keyframe poses turned by a known small rotation must come back as image corrections
// that cancel the shift they cause, the other keyframes unmoved, and alignment must not cost PSNR.
#include <gtest/gtest.h>

#include <map>

#include "../common/registered_site.hpp"
#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline {
namespace {

testing::RegisteredSite& Site() {
  static std::unique_ptr<testing::RegisteredSite> site = [] {
    auto s = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
    RemapToSynthMaterials(s->asbuilt);
    return s;
  }();
  return *site;
}

TextureOptions TinyOptions() {
  TextureOptions o;
  o.texel_size_m = 0.02;  // as texture_test.cpp
  return o;
}

std::map<int, Eigen::Vector2d> Corrections(const TextureReport& report) {
  std::map<int, Eigen::Vector2d> out;
  for (const auto& v : report.alignment.views) out[v.keyframe] = Eigen::Vector2d(v.dx_px, v.dy_px);
  return out;
}

Eigen::Vector2d Pixel(const Camera& camera, const Rigid3d& cam_from_cad, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = cam_from_cad * p;
  double u, v;
  camera.PixelFromNormalized(q.x() / q.z(), q.y() / q.z(), &u, &v);
  return {u, v};
}

TEST(ViewAlignment, CancelsAKnownImageShift) {
  const SpatialDatabase& db = *Site().db;
  TextureReport base;
  ASSERT_TRUE(TextureRegion(db, TinyOptions(), &base).ok());
  ASSERT_TRUE(base.alignment.ran);
  const auto before = Corrections(base);
  ASSERT_GE(base.alignment.views_aligned, 8);
  // The registered poses are off by the map's noise and the registration's error: under a pixel.
  EXPECT_LT(base.alignment.max_shift_px, 1.0);
  EXPECT_LT(base.alignment.residual_rms_px, 0.3);

  // Two keyframes turned about their centres, by 3 mrad about the camera's y and x axes: each
  // image moves by ~1.5 px (f = 500 px; more towards the borders), one along u, the other along v.
  const int a = base.alignment.views[base.alignment.views.size() / 3].keyframe;
  const int b = base.alignment.views[2 * base.alignment.views.size() / 3].keyframe;
  ProjectData project = db.project();
  const double angle = 0.003;
  const std::map<int, Eigen::Vector3d> axes = {{a, Eigen::Vector3d::UnitY()},
                                               {b, -Eigen::Vector3d::UnitX()}};
  std::map<int, Eigen::Vector2d> moved;  // how far each turned keyframe's image moves (pixels)
  for (const auto& [k, axis] : axes) {
    const Rigid3d original = project.keyframe_cam_from_cad[k];
    const Rigid3d turn(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)), Eigen::Vector3d::Zero());
    project.keyframe_cam_from_cad[k] = turn * original;
    // The mean move of the CAD points a grid of its pixels sees (what one shift per image fits).
    const Camera& camera = db.CameraOf(k);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (int gy = 0; gy < 5; ++gy)
      for (int gx = 0; gx < 9; ++gx) {
        const Eigen::Vector2d px((gx + 0.5) * camera.width / 9.0, (gy + 0.5) * camera.height / 5.0);
        const Eigen::Vector2d xy = camera.NormalizedFromPixel(px);
        const Eigen::Vector3d ray =
            original.rotation.conjugate() * Eigen::Vector3d(xy.x(), xy.y(), 1);
        const auto hit = db.scene().FirstHit(original.Center(), ray);
        if (!hit) continue;
        sum += Pixel(camera, project.keyframe_cam_from_cad[k], hit->point) -
               Pixel(camera, original, hit->point);
        ++count;
      }
    ASSERT_GT(count, 20);
    moved[k] = sum / count;
    EXPECT_NEAR(moved[k].norm(), 1.6, 0.2);
  }
  EXPECT_GT(std::abs(moved[a].x()), 1.4);
  EXPECT_GT(std::abs(moved[b].y()), 1.4);
  auto turned = SpatialDatabase::FromData(std::move(project), db.cad());
  ASSERT_TRUE(turned.ok()) << turned.error().message;
  TextureReport report;
  ASSERT_TRUE(TextureRegion(**turned, TinyOptions(), &report).ok());
  const auto after = Corrections(report);
  // Corrections are relative: a shift common to all keyframes moves the whole texture on the
  // facade, which overlapping views cannot see (the solve's weak prior picks the smallest). Up to
  // that common shift (the mean change of the keyframes not turned, itself small), the turned
  // keyframes' corrections cancel their move and the others stay where they were.
  Eigen::Vector2d common = Eigen::Vector2d::Zero();
  int others = 0;
  for (const auto& [k, c] : before)
    if (!moved.count(k) && after.count(k)) common += after.at(k) - c, ++others;
  ASSERT_GT(others, 5);
  common /= others;
  EXPECT_LT(common.norm(), 0.3);
  for (const auto& [k, c] : before) {
    ASSERT_TRUE(after.count(k)) << "keyframe " << k;
    const Eigen::Vector2d expected = moved.count(k) ? Eigen::Vector2d(c - moved[k]) : c;
    EXPECT_LT((after.at(k) - common - expected).norm(), 0.25)
        << "keyframe " << k << ": " << (after.at(k) - common).transpose() << " expected "
        << expected.transpose();
  }
}

TEST(ViewAlignment, DoesNotLowerPsnr) {
  const SpatialDatabase& db = *Site().db;
  TextureOptions off = TinyOptions();
  off.align_views = false;
  TextureReport report_off, report_on;
  auto plain = TextureRegion(db, off, &report_off);
  auto aligned = TextureRegion(db, TinyOptions(), &report_on);
  ASSERT_TRUE(plain.ok() && aligned.ok());
  EXPECT_FALSE(report_off.alignment.ran);
  EXPECT_TRUE(report_on.alignment.ran);
  EXPECT_GE(report_on.alignment.patches_used, 15);  // 20 on the tiny site's 20 keyframes
  EXPECT_GE(report_on.alignment.views_aligned, 10);
  TextureEvalOptions eval;
  eval.views = 4;
  const auto& site = Site();
  const TruthViews truth = RenderTruthViews(site.site, *site.asbuilt_scene, eval);
  const auto q_off =
      EvaluateTexture(site.site, site.asbuilt, *site.asbuilt_scene, truth, *plain, eval);
  const auto q_on =
      EvaluateTexture(site.site, site.asbuilt, *site.asbuilt_scene, truth, *aligned, eval);
  EXPECT_GT(q_on.mean_psnr_db, q_off.mean_psnr_db - 0.05);
  EXPECT_GT(q_on.pooled_psnr_db, q_off.pooled_psnr_db - 0.05);
}

}  // namespace
}  // namespace plumbline
