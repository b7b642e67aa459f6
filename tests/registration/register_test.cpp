// The registration pipeline on the tiny site (ctest fixture synth_generate_tiny).
#include "plumbline/registration/register.hpp"
#include "plumbline/eval/click_faults.hpp"
#include "plumbline/eval/registration_truth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <regex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/slam/map_io.hpp"

namespace plumbline {
namespace {

struct Fixture {
  Site site;
  SlamMap map;
  CadModel cad;
  std::unique_ptr<RayCaster> scene;
  RegistrationClicks clicks;
  std::vector<Rigid3d> truth;
};

const Fixture& Tiny() {
  static Fixture* f = [] {
    auto* out = new Fixture;
    out->site = *LoadSite(TINY_SITE);
    out->map = *ReadColmapText(out->site.map_colmap);
    out->cad = *LoadCadModel(out->site.cad_model);
    out->scene = std::make_unique<RayCaster>(out->cad);
    out->clicks = *ReadClicksJson(out->site.ground_truth);
    for (const auto& kf : out->site.keyframes) out->truth.push_back(kf.cam_from_cad);
    return out;
  }();
  return *f;
}

RegistrationInput Input(const Fixture& f) {
  RegistrationInput in;
  in.map = &f.map;
  in.cad = f.scene.get();
  in.images_dir = f.site.images_dir;
  in.clicks = f.clicks;
  return in;
}

TEST(Register, PaperAndRefinedOnTheTinySite) {
  const Fixture& f = Tiny();
  RegistrationOptions o;
  o.method = "refined";
  const RegistrationReport r = RegisterMap(Input(f), o);
  ASSERT_TRUE(r.success) << r.message;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(r.matches[i].ok);
    // The NCC match in keyframe 1 lands on the true as-built corner's projection.
    EXPECT_GT(r.matches[i].score, 0.8);
  }
  const RegistrationErrors paper =
      CompareWithTruth(r.cad_from_map_paper, f.site.cad_from_map, f.map, f.truth);
  const RegistrationErrors refined =
      CompareWithTruth(r.cad_from_map, f.site.cad_from_map, f.map, f.truth);
  std::printf(
      "tiny site: paper rot %.4f deg centre %.4f m scale %.5f | refined rot %.4f deg centre %.4f m "
      "scale %.5f\n",
      paper.rotation_error_deg, paper.center_error_m, paper.scale_error_rel,
      refined.rotation_error_deg, refined.center_error_m, refined.scale_error_rel);
  // The bar (measured on the paper preset in docs/registration.md); the tiny site's
  // 640x360 images and 4k points must meet it too.
  EXPECT_LT(refined.rotation_error_deg, 0.05);
  EXPECT_LT(refined.center_error_m, 0.02);
  EXPECT_LT(refined.scale_error_rel, 0.002);
  // The refinement must beat the paper's four-point alignment.
  EXPECT_LT(refined.center_error_m, paper.center_error_m);
  EXPECT_GT(r.refine.scale_sigma_rel, 0);
  EXPECT_GT(r.refine.rotation_sigma_deg, 0);
}

TEST(Register, BadClicksFailWithAMessage) {
  const Fixture& f = Tiny();
  RegistrationInput in = Input(f);
  // Repeated click.
  in.clicks.pixels[2] = in.clicks.pixels[1];
  RegistrationReport r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("same pixel"), std::string::npos) << r.message;
  // Collinear CAD points and pixels.
  in = Input(f);
  for (int i = 0; i < 4; ++i) {
    in.clicks.cad_points[i] =
        f.clicks.cad_points[0] + i * (f.clicks.cad_points[1] - f.clicks.cad_points[0]) / 3.0;
    in.clicks.pixels[i] = f.clicks.pixels[0] + i * (f.clicks.pixels[1] - f.clicks.pixels[0]) / 3.0;
  }
  r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
  // A click outside the image.
  in = Input(f);
  in.clicks.pixels[3] = {-20, 50};
  r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("outside"), std::string::npos) << r.message;
}

TEST(Register, UnreadableImageAndShortMapFail) {
  const Fixture& f = Tiny();
  RegistrationInput in = Input(f);
  in.images_dir = std::filesystem::path(TINY_SITE) / "no-such-images";
  RegistrationReport r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("kf_0000.jpg"), std::string::npos) << r.message;
  SlamMap one = f.map;
  one.keyframes.resize(1);
  in = Input(f);
  in.map = &one;
  r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("fewer than 2 keyframes"), std::string::npos) << r.message;
}

TEST(Register, CornersNotInKeyframeOneFail) {
  // Keyframe 1 replaced by a view of the sky: the corners cannot be found there.
  const Fixture& f = Tiny();
  const std::filesystem::path dir = std::filesystem::path(TINY_SITE).parent_path() / "register-sky";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(f.site.images_dir / "kf_0000.jpg", dir / "kf_0000.jpg",
                             std::filesystem::copy_options::overwrite_existing);
  // A flat grey JPEG: minimal valid file written by hand is awkward; reuse a far keyframe instead,
  // which shows another part of the facade, so the corners' epipolar curves find nothing good.
  std::filesystem::copy_file(f.site.images_dir / f.map.keyframes.back().image, dir / "kf_0001.jpg",
                             std::filesystem::copy_options::overwrite_existing);
  RegistrationInput in = Input(f);
  in.images_dir = dir;
  const RegistrationReport r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("keyframe 1"), std::string::npos) << r.message;
}

// The truth for `map`'s keyframes, matched by image name (the map may be reordered or renumbered).
std::vector<Rigid3d> TruthByImage(const Fixture& f, const SlamMap& map) {
  std::vector<Rigid3d> truth;
  for (const Keyframe& k : map.keyframes)
    for (const SiteKeyframeTruth& t : f.site.keyframes)
      if (std::filesystem::path(t.image).filename() == k.image) truth.push_back(t.cam_from_cad);
  return truth;
}

TEST(Register, SecondKeyframeIsChosenByOverlapAndSaid) {
  const Fixture& f = Tiny();
  const RegistrationReport r = RegisterMap(Input(f));
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_FALSE(r.second_view_candidates.empty());
  // Ranked by shared map points; the clicked keyframe is never its own partner.
  for (std::size_t c = 0; c < r.second_view_candidates.size(); ++c) {
    EXPECT_NE(r.second_view_candidates[c].keyframe, r.keyframe0);
    if (c)
      EXPECT_LE(r.second_view_candidates[c].shared_points,
                r.second_view_candidates[c - 1].shared_points);
  }
  const auto chosen =
      std::find_if(r.second_view_candidates.begin(), r.second_view_candidates.end(),
                   [&](const SecondViewCandidate& c) { return c.keyframe == r.keyframe1; });
  ASSERT_NE(chosen, r.second_view_candidates.end());
  EXPECT_TRUE(chosen->consistent);
  EXPECT_LT(chosen->quad_residual_rel, 0.05);
  // Every candidate that saw the four corners agrees on where they are.
  int consistent = 0;
  for (const SecondViewCandidate& c : r.second_view_candidates) consistent += c.consistent;
  EXPECT_EQ(chosen->support, consistent - 1);
  EXPECT_NE(RegistrationReportJson(r).find("second_keyframe_candidates"), std::string::npos);
}

TEST(Register, AMapThatIsNotTheSimulatorsRegistersAsWell) {
  // COLMAP's kind of map: ids that start at 17 and have gaps, keyframes not in capture order,
  // two cameras (the same intrinsics under two ids), and a world frame in which keyframe 0 is
  // not at the identity (a similarity applied to every pose and point).
  const Fixture& f = Tiny();
  SlamMap map = f.map;
  Camera second = map.cameras[0];
  second.id = 42;
  map.cameras.push_back(second);
  const Sim3d world_from_old(
      2.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(10, -4, 7));
  std::map<std::int64_t, std::int64_t> new_id;
  for (std::size_t k = 0; k < map.keyframes.size(); ++k) {
    Keyframe& kf = map.keyframes[k];
    new_id[kf.id] = 17 + 3 * static_cast<std::int64_t>(k) + (k % 2);
    kf.id = new_id[kf.id];
    if (k % 2) kf.camera_id = 42;
    kf.cam_from_world = TransformPose(kf.cam_from_world, world_from_old);
  }
  for (MapPoint& p : map.points) {
    p.position = world_from_old * p.position;
    p.reference_keyframe = new_id[p.reference_keyframe];
    for (Observation& o : p.observations) o.keyframe_id = new_id[o.keyframe_id];
  }
  std::mt19937 rng(3);
  std::shuffle(map.keyframes.begin(), map.keyframes.end(), rng);
  RegistrationInput in = Input(f);
  in.map = &map;
  in.clicks.image = f.map.FindKeyframe(f.clicks.keyframe)->image;  // by name: the id changed
  in.clicks.keyframe = -1;
  const RegistrationReport r = RegisterMap(in);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.keyframe0, new_id[f.clicks.keyframe]);
  const RegistrationErrors e = CompareKeyframesWithTruth(r.cad_from_map, map, TruthByImage(f, map));
  std::printf("renumbered map: rot %.4f deg centre %.4f m scale %.5f, second keyframe %lld\n",
              e.rotation_error_deg, e.center_error_m, e.scale_error_rel,
              static_cast<long long>(r.keyframe1));
  EXPECT_LT(e.rotation_error_deg, 0.05);
  EXPECT_LT(e.center_error_m, 0.02);
  EXPECT_LT(e.scale_error_rel, 0.002);
}

TEST(Register, ClicksNamingAnUnknownKeyframeOrImageSaySo) {
  const Fixture& f = Tiny();
  RegistrationInput in = Input(f);
  in.clicks.keyframe = 999;
  RegistrationReport r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("keyframe 999, which the map does not have"), std::string::npos)
      << r.message;
  in.clicks.image = "no_such_image.jpg";
  r = RegisterMap(in);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("no_such_image.jpg"), std::string::npos) << r.message;
}

TEST(Register, ARepeatedCornerAlongTheEpipolarCurveIsResolvedByTheQuadrilateral) {
  // The facade repeats: a copy of corner 1's surroundings is pasted into the second keyframe where
  // corner 1's epipolar curve passes 1.3 times deeper, and the true place made noisier, so
  // that the copy is the best NCC peak. The paper's "best peak" would take it; the four corners
  // must form the clicked quadrilateral, so registration takes the true one.
  const Fixture& f = Tiny();
  RegistrationOptions one;
  one.second_view.max_candidates = 1;  // only the best-overlap keyframe: no votes to help
  const RegistrationReport clean = RegisterMap(Input(f), one);
  ASSERT_TRUE(clean.success) << clean.message;
  const Keyframe& kf0 = *f.map.FindKeyframe(clean.keyframe0);
  const Keyframe& kf1 = *f.map.FindKeyframe(clean.keyframe1);
  const Camera& cam = f.map.cameras[0];
  const Eigen::Vector3d c0 = kf0.cam_from_world.Center();
  const Eigen::Vector3d deeper = c0 + 1.3 * (clean.triangulated[0].point_in_world - c0);
  const auto fake_px = cam.Project(kf1.cam_from_world * deeper);
  ASSERT_TRUE(fake_px.has_value());
  const Eigen::Vector2d true_px = clean.matches[0].pixel;
  ASSERT_GT((*fake_px - true_px).norm(), 12.0);

  const std::filesystem::path dir =
      std::filesystem::path(TINY_SITE).parent_path() / "register-repeated";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const auto& e : std::filesystem::directory_iterator(f.site.images_dir))
    std::filesystem::copy_file(e.path(), dir / e.path().filename());
  cv::Mat image = cv::imread((f.site.images_dir / kf1.image).string());
  const int half = 12;
  // The copy is taken at the true match's sub-pixel position and pasted at whole pixels, so that
  // it looks to the matcher exactly as the true corner did; the true corner is then made noisier.
  const cv::Point at(static_cast<int>(std::lround(fake_px->x())),
                     static_cast<int>(std::lround(fake_px->y())));
  const cv::Rect to(at.x - half, at.y - half, 2 * half + 1, 2 * half + 1);
  const cv::Rect from(static_cast<int>(std::lround(true_px.x())) - half,
                      static_cast<int>(std::lround(true_px.y())) - half, 2 * half + 1,
                      2 * half + 1);
  ASSERT_EQ((from & cv::Rect(0, 0, image.cols, image.rows)), from);
  ASSERT_EQ((to & cv::Rect(0, 0, image.cols, image.rows)), to);
  cv::Mat patch;
  cv::getRectSubPix(image, to.size(),
                    cv::Point2f(static_cast<float>(true_px.x()), static_cast<float>(true_px.y())),
                    patch);
  patch.copyTo(image(to));
  cv::Mat noise(from.size(), CV_16SC3);
  cv::RNG(1).fill(noise, cv::RNG::NORMAL, 0, 18);
  cv::Mat noisy;
  image(from).convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(image(from), CV_8UC3);
  ASSERT_TRUE(cv::imwrite((dir / kf1.image).string(), image, {cv::IMWRITE_JPEG_QUALITY, 100}));

  RegistrationInput in = Input(f);
  in.images_dir = dir;
  const RegistrationReport r = RegisterMap(in, one);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.keyframe1, kf1.id);
  // The copy really was the best peak, and the true one was taken.
  for (const NccPeak& p : r.matches[0].peaks)
    std::printf("peak (%.1f, %.1f) NCC %.3f; fake (%.1f, %.1f), true (%.1f, %.1f)\n", p.pixel.x(),
                p.pixel.y(), p.score, fake_px->x(), fake_px->y(), true_px.x(), true_px.y());
  ASSERT_GE(r.matches[0].peaks.size(), 2u);
  EXPECT_LT((r.matches[0].peaks[0].pixel - Eigen::Vector2d(at.x, at.y)).norm(), 1.0);
  EXPECT_GT(r.peak_used[0], 0);
  EXPECT_LT((r.matches[0].pixel - true_px).norm(), 1.0);
  const RegistrationErrors e =
      CompareWithTruth(r.cad_from_map, f.site.cad_from_map, f.map, f.truth);
  EXPECT_LT(e.center_error_m, 0.02);
  // With one peak per corner (the paper's matcher) the copy is taken and nothing fits.
  RegistrationOptions paper_like = one;
  paper_like.ncc.max_peaks = 1;
  const RegistrationReport refused = RegisterMap(in, paper_like);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("quadrilateral"), std::string::npos) << refused.message;
}

// Issue 15 item 6: the faulty clicks of three keyframes (pixels swapped, CAD order changed, a click
// on the neighbouring window, collinear pixels, a keyframe that does not see the window) are all
// refused with a message naming a click, where without the checks some got through wrong; the
// true clicks (two noise draws per keyframe) register exactly as without the checks.
TEST(Register, FaultyClicksAreRefusedNamingTheClick) {
  const Fixture& f = Tiny();
  ClickFaultOptions o;
  o.keyframes = 3;
  o.true_draws = 2;
  const Result<ClickFaultReport> with = EvaluateClickFaults(f.site, o);
  ASSERT_TRUE(with) << with.error().message;
  o.without_click_checks = true;
  const Result<ClickFaultReport> without = EvaluateClickFaults(f.site, o);
  ASSERT_TRUE(without) << without.error().message;
  ASSERT_EQ(with->cases.size(), without->cases.size());
  EXPECT_EQ(with->keyframes_used, 3);
  for (const char* kind : {"swap", "cad order", "neighbour", "collinear", "unseen keyframe"}) {
    const ClickFaultCounts n = CountClickFaults(*with, kind);
    std::printf("%-16s %2d cases: %2d refused, %d right, %d wrong (without the checks: %d wrong)\n",
                kind, n.cases, n.refused, n.right, n.wrong, CountClickFaults(*without, kind).wrong);
    EXPECT_GT(n.cases, 0) << kind;
    EXPECT_EQ(n.refused, n.cases) << kind;
  }
  EXPECT_GT(CountClickFaults(*without, "faulty").wrong, 0);  // what the checks are for
  for (std::size_t i = 0; i < with->cases.size(); ++i) {
    const ClickFaultCase& c = with->cases[i];
    if (c.kind == "true") {
      EXPECT_EQ(c.outcome, ClickFaultOutcome::kRight) << c.name << ": " << c.message;
      // The same alignment as without the checks, to the last bit.
      EXPECT_EQ(c.errors.rotation_error_deg, without->cases[i].errors.rotation_error_deg);
      EXPECT_EQ(c.errors.center_error_m, without->cases[i].errors.center_error_m);
      EXPECT_LT(c.errors.rotation_error_deg, 0.05) << c.name;
      EXPECT_LT(c.errors.center_error_m, 0.02) << c.name;
    } else if (c.outcome == ClickFaultOutcome::kRefused) {
      EXPECT_TRUE(std::regex_search(c.message, std::regex("(clicks?|CAD points?) [1-4]")))
          << c.name << ": " << c.message;
    }
  }
}

}  // namespace
}  // namespace plumbline
