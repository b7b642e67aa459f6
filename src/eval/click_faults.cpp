// Faulty registration clicks against a site's ground truth (click_faults.hpp).
#include "plumbline/eval/click_faults.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/eval/site_truth.hpp"
#include "plumbline/registration/click_checks.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// One set of clicks to register, and what it is.
struct Variant {
  std::string kind, name;
  RegistrationClicks clicks;
};

// The true clicks of one keyframe: the window they are on and its index in site.windows.
struct TrueClicks {
  RegistrationClicks clicks;
  std::array<Vector2d, 4> pixels_true;
  std::size_t window = 0;
  std::size_t site_keyframe = 0;  // index into site.keyframes
};

std::size_t WindowIndex(const Site& site, const std::string& element) {
  for (std::size_t w = 0; w < site.windows.size(); ++w)
    if (site.windows[w].element == element) return w;
  return site.windows.size();
}

// The site's keyframes faulted: its clicked one, then `count - 1` others spread evenly.
std::vector<std::size_t> FaultedKeyframes(const Site& site, int count) {
  std::size_t first = 0;
  for (std::size_t k = 0; k < site.keyframes.size(); ++k)
    if (site.keyframes[k].id == site.clicks.keyframe) first = k;
  std::vector<std::size_t> out{first};
  const std::size_t n = site.keyframes.size();
  for (int i = 1; i < count && static_cast<std::size_t>(i) < n; ++i)
    out.push_back((first + i * n / static_cast<std::size_t>(count)) % n);
  return out;
}

// Draw `draw` of keyframe k's true clicks; draw 0 of the site's clicked keyframe is its own.
Result<TrueClicks> TrueClicksOf(const Site& site, std::size_t k, int draw, std::uint64_t seed) {
  TrueClicks t;
  t.site_keyframe = k;
  SiteClicks c = site.clicks;
  if (site.keyframes[k].id != site.clicks.keyframe) {
    auto from_truth = ClicksFromTruth(site, site.keyframes[k].image, seed + 7919 * k);
    if (!from_truth) return from_truth.error();
    c = *from_truth;
  }
  t.window = WindowIndex(site, c.element);
  if (t.window == site.windows.size())
    return Error{"the site's windows do not include the clicked " + c.element};
  t.clicks.keyframe = site.keyframes[k].id;
  t.clicks.cad_points = c.cad_points;
  t.clicks.pixels = c.pixels;
  t.pixels_true = c.pixels_true;
  if (draw > 0) {
    std::mt19937_64 rng(seed + 104729 * k + 31 * static_cast<std::uint64_t>(draw));
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int i = 0; i < 4; ++i)
      t.clicks.pixels[i] =
          c.pixels_true[i] + site.config.click_noise_px * Vector2d(gauss(rng), gauss(rng));
  }
  return t;
}

Vector3d Normal(const SiteWindowTruth& w) {
  return (w.design_corners[1] - w.design_corners[0])
      .cross(w.design_corners[3] - w.design_corners[0])
      .normalized();
}
Vector3d Centre(const SiteWindowTruth& w) {
  return 0.25 *
         (w.design_corners[0] + w.design_corners[1] + w.design_corners[2] + w.design_corners[3]);
}

// The other windows in the clicked window's facade plane, nearest first.
std::vector<std::size_t> Neighbours(const Site& site, std::size_t clicked) {
  const SiteWindowTruth& c = site.windows[clicked];
  std::vector<std::size_t> out;
  for (std::size_t w = 0; w < site.windows.size(); ++w)
    if (w != clicked && Normal(site.windows[w]).dot(Normal(c)) > 0.99 &&
        std::abs((Centre(site.windows[w]) - Centre(c)).dot(Normal(c))) < 0.05)
      out.push_back(w);
  std::sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) {
    return (Centre(site.windows[a]) - Centre(c)).norm() <
           (Centre(site.windows[b]) - Centre(c)).norm();
  });
  return out;
}

// Each pair of pixels swapped; the CAD corners rotated by one, two, three places and reversed.
void OrderFaults(const RegistrationClicks& base, std::vector<Variant>& out) {
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      Variant v{"swap", "swap " + std::to_string(i + 1) + "-" + std::to_string(j + 1), base};
      std::swap(v.clicks.pixels[i], v.clicks.pixels[j]);
      out.push_back(v);
    }
  for (int shift = 1; shift < 4; ++shift) {
    Variant v{"cad order", "CAD corners rotated by " + std::to_string(shift), base};
    for (int i = 0; i < 4; ++i) v.clicks.cad_points[i] = base.cad_points[(i + shift) % 4];
    out.push_back(v);
  }
  Variant reversed{"cad order", "CAD corners reversed", base};
  for (int i = 0; i < 4; ++i) reversed.clicks.cad_points[i] = base.cad_points[3 - i];
  out.push_back(reversed);
}

// The four pixels on the diagonal from click 1 to click 3, exactly and 3 px off it.
void CollinearFaults(const RegistrationClicks& base, std::vector<Variant>& out) {
  const Vector2d a = base.pixels[0], d = base.pixels[2] - base.pixels[0];
  const Vector2d across = Vector2d(-d.y(), d.x()).normalized();
  const std::array<double, 4> along{0, 1.0 / 3, 1, 2.0 / 3};
  for (double off : {0.0, 3.0}) {
    Variant v{"collinear", off == 0 ? "pixels on one line" : "pixels 3 px off one line", base};
    for (int i = 0; i < 4; ++i)
      v.clicks.pixels[i] = a + along[i] * d + (i % 2 ? off : 0.0) * across;
    out.push_back(v);
  }
}

// Each click moved to the same as-built corner of the nearest neighbouring window whose corner
// the keyframe shows (the click's own noise kept); skipped when none does.
void NeighbourFaults(const Site& site, const TrueClicks& t, std::vector<Variant>& out,
                     int* skipped) {
  const Rigid3d& cam_from_cad = site.keyframes[t.site_keyframe].cam_from_cad;
  for (int i = 0; i < 4; ++i) {
    bool made = false;
    for (std::size_t w : Neighbours(site, t.window)) {
      const auto px = site.camera.Project(cam_from_cad * site.windows[w].asbuilt_corners[i]);
      if (!px || !site.camera.IsInside(*px)) continue;
      Variant v{"neighbour", "click " + std::to_string(i + 1) + " on " + site.windows[w].element,
                t.clicks};
      v.clicks.pixels[i] = *px + (t.clicks.pixels[i] - t.pixels_true[i]);
      out.push_back(v);
      made = true;
      break;
    }
    *skipped += !made;
  }
}

// The clicks given to up to two keyframes that see none of the window's corners, a third and two
// thirds of the way round the site from the clicked one.
void UnseenFaults(const Site& site, const TrueClicks& t, std::vector<Variant>& out) {
  const std::size_t n = site.keyframes.size();
  const SiteWindowTruth& w = site.windows[t.window];
  auto sees_none = [&](std::size_t k) {
    for (const Vector3d& c : w.asbuilt_corners) {
      const auto px = site.camera.Project(site.keyframes[k].cam_from_cad * c);
      if (px && site.camera.IsInside(*px)) return false;
    }
    return true;
  };
  for (std::size_t start : {t.site_keyframe + n / 3, t.site_keyframe + 2 * n / 3})
    for (std::size_t step = 0; step < n; ++step) {
      const std::size_t k = (start + step) % n;
      if (!sees_none(k)) continue;
      Variant v{"unseen keyframe", "clicks on keyframe " + std::to_string(site.keyframes[k].id),
                t.clicks};
      v.clicks.keyframe = site.keyframes[k].id;
      out.push_back(v);
      break;
    }
}

// The site's parts a registration needs, loaded once.
struct Loaded {
  SlamMap map;
  CadModel cad;
  std::unique_ptr<RayCaster> scene;
  std::vector<Rigid3d> truth;  // per map keyframe
  std::vector<Vector3d> points_in_map;
};

Result<std::unique_ptr<Loaded>> Load(const Site& site) {
  auto out = std::make_unique<Loaded>();
  auto map = ReadColmapText(site.map_colmap);
  if (!map) return map.error();
  out->map = std::move(*map);
  for (const MapPoint& p : out->map.points) out->points_in_map.push_back(p.position);
  auto cad = LoadCadModel(site.cad_model);
  if (!cad) return cad.error();
  out->cad = std::move(*cad);
  out->scene = std::make_unique<RayCaster>(out->cad);
  bool all_found = false;
  out->truth = TrueCamFromCadByImage(site, out->map, &all_found);
  if (!all_found) return Error{site.dir.string() + ": a map keyframe has no true pose in the site"};
  return out;
}

ClickFaultCase Run(const Site& site, const Loaded& l, const Variant& v,
                   const ClickFaultOptions& o) {
  ClickFaultCase c;
  c.kind = v.kind;
  c.name = v.name;
  c.keyframe = v.clicks.keyframe;
  RegistrationInput in;
  in.map = &l.map;
  in.cad = l.scene.get();
  in.images_dir = site.images_dir;
  in.clicks = v.clicks;
  RegistrationOptions ro = o.registration;
  if (o.without_click_checks) {
    ro.min_click_spread = 0;
    ro.max_corner_offset_rel = INFINITY;
    ro.min_map_on_model_fraction = 0;
    ro.max_hidden_corners = 4;
    ro.max_image_up_angle_deg = 180;
  }
  const RegistrationReport r = RegisterMap(in, ro);
  const PoseFromFourReport& p = r.first_keyframe_pose;
  c.p3p_max_residual_px = *std::max_element(p.residuals_px.begin(), p.residuals_px.end());
  double size = 0;
  for (const Vector3d& a : v.clicks.cad_points)
    for (const Vector3d& b : v.clicks.cad_points) size = std::max(size, (a - b).norm());
  c.horn_rms_rel = size > 0 ? r.horn_rms_m / size : 0;
  c.click_spread = QuadSpread(v.clicks.pixels);
  if ((r.horn_rms_m > 0 || r.success) && size > 0)  // Horn ran
    for (int i = 0; i < 4; ++i)
      c.corner_offset_rel = std::max(
          c.corner_offset_rel,
          (r.cad_from_map * r.triangulated[i].point_in_world - v.clicks.cad_points[i]).norm() /
              size);
  c.refine_inlier_fraction =
      r.refine.points_used ? static_cast<double>(r.refine.inliers) / r.refine.points_used : 0;
  c.refine_click_max_px =
      std::max(r.refine.click_rms_px_keyframe0, r.refine.click_rms_px_keyframe1);
  if (r.horn_rms_m > 0 || r.success) {
    const Rigid3d cam0_from_cad =
        TransformPose(l.map.FindKeyframe(r.keyframe0)->cam_from_world, r.cad_from_map);
    c.image_up_angle_deg = ImageUpAngleDeg(cam0_from_cad, l.cad.up_axis);
    c.map_on_model_fraction = FractionNearModel(l.points_in_map, r.cad_from_map, *l.scene,
                                                o.registration.map_on_model_distance_m,
                                                o.registration.map_on_model_points);
    for (const Vector3d& x : v.clicks.cad_points) {
      const Vector3d d = x - cam0_from_cad.Center();
      const double margin = o.registration.corner_occlusion_margin_m;
      c.hidden_corners +=
          l.scene->Occluded(cam0_from_cad.Center(), d.normalized(), 0, d.norm() - margin);
    }
  }
  if (!r.success) {
    c.outcome = ClickFaultOutcome::kRefused;
    c.message = r.message;
    return c;
  }
  c.errors = CompareWithTruth(r.cad_from_map, site.cad_from_map, l.map, l.truth);
  const bool right = c.errors.rotation_error_deg < o.max_rotation_error_deg &&
                     c.errors.center_error_m < o.max_center_error_m;
  c.outcome = right ? ClickFaultOutcome::kRight : ClickFaultOutcome::kWrong;
  return c;
}

// Every variant of one faulted keyframe: its true draws, then each fault of draw 0.
Result<std::vector<Variant>> VariantsOf(const Site& site, std::size_t k, const ClickFaultOptions& o,
                                        int* skipped) {
  std::vector<Variant> out;
  TrueClicks first;
  for (int d = 0; d < o.true_draws; ++d) {
    auto t = TrueClicksOf(site, k, d, o.seed);
    if (!t) return t.error();
    if (d == 0) first = *t;
    out.push_back({"true", "true clicks, draw " + std::to_string(d), t->clicks});
  }
  OrderFaults(first.clicks, out);
  NeighbourFaults(site, first, out, skipped);
  CollinearFaults(first.clicks, out);
  UnseenFaults(site, first, out);
  return out;
}

}  // namespace

Status ClickFaultOptions::Check() const {
  namespace rule = option_rules;
  return rule::FirstError({
      rule::CountAtLeast("keyframes", keyframes, 1),
      rule::CountAtLeast("true_draws", true_draws, 1),
      rule::Positive("max_rotation_error_deg", max_rotation_error_deg),
      rule::Positive("max_center_error_m", max_center_error_m),
      rule::Within("registration", registration.Check()),
  });
}

const char* ClickFaultOutcomeName(ClickFaultOutcome outcome) {
  switch (outcome) {
    case ClickFaultOutcome::kRefused:
      return "refused";
    case ClickFaultOutcome::kRight:
      return "right";
    case ClickFaultOutcome::kWrong:
      return "WRONG";
  }
  return "?";
}

ClickFaultCounts CountClickFaults(const ClickFaultReport& report, const std::string& kind) {
  ClickFaultCounts n;
  for (const ClickFaultCase& c : report.cases) {
    if (kind == "faulty" ? c.kind == "true" : c.kind != kind) continue;
    ++n.cases;
    n.refused += c.outcome == ClickFaultOutcome::kRefused;
    n.right += c.outcome == ClickFaultOutcome::kRight;
    n.wrong += c.outcome == ClickFaultOutcome::kWrong;
  }
  return n;
}

Result<ClickFaultReport> EvaluateClickFaults(const Site& site, const ClickFaultOptions& o) {
  if (const Status s = o.Check(); !s) return s.error();
  if (!site.has_ground_truth) return Error{site.dir.string() + ": the site has no ground truth"};
  auto loaded = Load(site);
  if (!loaded) return loaded.error();
  ClickFaultReport report;
  for (std::size_t k : FaultedKeyframes(site, o.keyframes)) {
    auto variants = VariantsOf(site, k, o, &report.skipped);
    if (!variants) continue;  // the keyframe shows no window whole: nothing to click there
    ++report.keyframes_used;
    for (const Variant& v : *variants) report.cases.push_back(Run(site, **loaded, v, o));
  }
  if (report.keyframes_used == 0)
    return Error{site.dir.string() + ": no faulted keyframe shows a window whole"};
  return report;
}

}  // namespace plumbline
