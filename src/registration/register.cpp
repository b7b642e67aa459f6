#include "plumbline/registration/register.hpp"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/registration/click_checks.hpp"
#include "plumbline/registration/horn.hpp"
#include "plumbline/slam/map_parts.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// Depths (map units, keyframe-0 camera) of map points observed in keyframe 0 near `pixel`: the
// range and the median; hi = 0 when there are none.
struct DepthRange {
  double lo = 1e300, hi = 0, median = 0;
};
DepthRange DepthPrior(const SlamMap& map, const Keyframe& kf0, const Eigen::Vector2d& pixel,
                      double radius_px) {
  DepthRange d;
  std::vector<double> depths;
  for (const MapPoint& p : map.points)
    for (const Observation& o : p.observations)
      if (o.keyframe_id == kf0.id && (o.pixel - pixel).norm() < radius_px) {
        const double z = (kf0.cam_from_world * p.position).z();
        if (z > 0) d.lo = std::min(d.lo, z), d.hi = std::max(d.hi, z), depths.push_back(z);
      }
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    d.median = depths[depths.size() / 2];
  }
  return d;
}

// The keyframe the clicks register, in the part of the map it belongs to. A map of several parts
// (a split reconstruction) has one frame per part: the clicks register the clicked keyframe's
// part, and only its points may pull the refinement.
struct ClickedView {
  SlamMap part_map;              // the clicked part, when the map has several
  const SlamMap* map = nullptr;  // &part_map or the whole map
  const Keyframe* keyframe = nullptr;
  const Camera* camera = nullptr;
};

// Fills `view`, and the report's part counts and keyframe0, for the clicked keyframe (which the
// map has). An error when its part is a single keyframe or its camera is missing.
Status SelectClickedView(const SlamMap& whole, std::int64_t clicked, RegistrationReport& r,
                         ClickedView& view) {
  const std::vector<int> parts = KeyframeParts(whole);
  r.map_parts = PartCount(parts);
  view.map = &whole;
  if (r.map_parts > 1) {
    std::size_t k0 = 0;
    while (whole.keyframes[k0].id != clicked) ++k0;
    std::vector<bool> keep(parts.size());
    for (std::size_t k = 0; k < parts.size(); ++k) keep[k] = parts[k] == parts[k0];
    view.part_map = SubMap(whole, keep);
    view.map = &view.part_map;
    if (view.part_map.keyframes.size() < 2)
      return Error{"keyframe " + std::to_string(clicked) +
                   " shares no map point with any other keyframe: click in a keyframe of the map's "
                   "main part"};
  }
  const SlamMap& map = *view.map;
  r.part_keyframes = static_cast<int>(map.keyframes.size());
  const auto it0 = std::find_if(map.keyframes.begin(), map.keyframes.end(),
                                [&](const Keyframe& k) { return k.id == clicked; });
  const Keyframe& kf0 = *it0;
  view.keyframe = &kf0;
  r.keyframe0 = kf0.id;
  view.camera = map.FindCamera(kf0.camera_id);
  if (!view.camera)
    return Error{"keyframe " + std::to_string(kf0.id) + ": its camera " +
                 std::to_string(kf0.camera_id) + " is not in the map"};
  return Ok{};
}

// An error when a click lies outside keyframe `kf0`, or two clicks (or two CAD points) coincide.
Status CheckClicks(const RegistrationClicks& clicks, const Camera& cam, std::int64_t kf0) {
  for (int i = 0; i < 4; ++i) {
    if (!cam.IsInside(clicks.pixels[i]))
      return Error{"click " + std::to_string(i + 1) + " (" + std::to_string(clicks.pixels[i].x()) +
                   ", " + std::to_string(clicks.pixels[i].y()) + ") is outside keyframe " +
                   std::to_string(kf0) + " (" + std::to_string(cam.width) + "x" +
                   std::to_string(cam.height) + ")"};
    for (int j = 0; j < i; ++j) {
      if ((clicks.pixels[i] - clicks.pixels[j]).norm() < 2.0)
        return Error{"clicks " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                     " are the same pixel"};
      if ((clicks.cad_points[i] - clicks.cad_points[j]).norm() < 1e-3)
        return Error{"CAD points " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                     " are the same point"};
    }
  }
  return Ok{};
}

// The second-view search's input: the clicks, and per corner the NCC depth range and prior depth
// from the map points seen near it in keyframe 0.
SecondViewInput SecondViewInputFor(const RegistrationInput& in, const SlamMap& map,
                                   const Keyframe& kf0, const GrayImage& image0,
                                   const RegistrationOptions& o) {
  SecondViewInput sv;
  sv.map = &map;
  sv.keyframe0 = kf0.id;
  sv.image0 = &image0;
  sv.images_dir = in.images_dir;
  sv.pixels0 = in.clicks.pixels;
  sv.cad_points = in.clicks.cad_points;
  for (int i = 0; i < 4; ++i) {
    const DepthRange prior = DepthPrior(map, kf0, in.clicks.pixels[i], o.depth_prior_radius_px);
    if (prior.hi > 0) {
      sv.min_depth[i] = o.depth_prior_near_factor * prior.lo;
      sv.max_depth[i] = o.depth_prior_far_factor * prior.hi;
      sv.prior_depth[i] = prior.median;
    }
  }
  return sv;
}

// Horn's similarity from the four triangulated corners to the CAD points: the paper's alignment,
// which becomes the report's cad_from_map. False when the points are degenerate.
bool AlignPaper(const RegistrationClicks& clicks, RegistrationReport& r) {
  std::vector<Eigen::Vector3d> in_map, in_cad;
  for (int i = 0; i < 4; ++i) {
    in_map.push_back(r.triangulated[i].point_in_world);
    in_cad.push_back(clicks.cad_points[i]);
  }
  const auto t = Clock::now();
  const auto horn = EstimateSimilarityHorn(in_map, in_cad);
  r.timings_ms["horn"] = Ms(t);
  if (!horn) return false;
  r.cad_from_map_paper = *horn;
  double sum = 0;
  for (int i = 0; i < 4; ++i) sum += (*horn * in_map[i] - in_cad[i]).squaredNorm();
  r.horn_rms_m = std::sqrt(sum / 4);
  r.cad_from_map = *horn;
  return true;
}

// The refinement's input: every map point (with its reference-keyframe depth) and both
// keyframes' clicks, anchored at the centre of the four triangulated corners.
RefineInput RefineInputFor(const RegistrationInput& in, const SlamMap& map, const Keyframe& kf0,
                           const Camera& cam, const Keyframe& kf1, const RegistrationReport& r) {
  RefineInput ri;
  ri.camera = &cam;
  ri.scene = in.cad;
  ri.points_in_map.reserve(map.points.size());
  for (const MapPoint& p : map.points) {
    ri.points_in_map.push_back(p.position);
    const Keyframe* ref = map.FindKeyframe(p.reference_keyframe);
    ri.reference_depth.push_back(ref ? (ref->cam_from_world * p.position).z() : 0.0);
  }
  ri.cad_points = in.clicks.cad_points;
  ri.pixels0 = in.clicks.pixels;
  for (int i = 0; i < 4; ++i) ri.pixels1[i] = r.matches[i].pixel;
  ri.cam0_from_map = kf0.cam_from_world;
  ri.cam1_from_map = kf1.cam_from_world;
  ri.camera1 = map.FindCamera(kf1.camera_id);
  const std::array<Triangulated, 4>& p = r.triangulated;
  ri.anchor_in_map = 0.25 * (p[0].point_in_world + p[1].point_in_world + p[2].point_in_world +
                             p[3].point_in_world);
  return ri;
}

// The clicks span an area, in the image and on the model (beyond CheckClicks' distinct points).
std::string CheckSpread(const RegistrationClicks& clicks, const RegistrationOptions& o) {
  if (std::string bad = CheckClickSpread(clicks.pixels, o.min_click_spread); !bad.empty())
    return bad;
  return CheckCadSpread(clicks.cad_points, o.min_click_spread);
}

// The alignment the report holds must explain the clicks it came from (click_checks.hpp): every
// triangulated corner near its CAD corner, keyframe 0 seeing the clicked corners from in front of
// the model and not upside down, and the map near the model. Empty when it does.
std::string CheckAlignment(const RegistrationClicks& clicks, const Keyframe& kf0, const Camera& cam,
                           const SlamMap& map, const RayCaster& scene, const RegistrationReport& r,
                           const RegistrationOptions& o) {
  std::array<Eigen::Vector3d, 4> in_map;
  for (int i = 0; i < 4; ++i) in_map[i] = r.triangulated[i].point_in_world;
  if (std::string bad = CheckCornerOffsets(in_map, clicks.cad_points, clicks.pixels, r.cad_from_map,
                                           o.max_corner_offset_rel);
      !bad.empty())
    return bad;
  const Rigid3d cam0_from_cad = TransformPose(kf0.cam_from_world, r.cad_from_map);
  if (std::string bad = CheckCornersSeen(clicks.cad_points, clicks.pixels, cam0_from_cad.Center(),
                                         scene, o.max_hidden_corners, o.corner_occlusion_margin_m);
      !bad.empty())
    return bad;
  if (std::string bad = CheckUpright(cam0_from_cad, scene.model().up_axis, o.max_image_up_angle_deg,
                                     clicks.cad_points, clicks.pixels, cam);
      !bad.empty())
    return bad;
  std::vector<Eigen::Vector3d> points_in_map;
  points_in_map.reserve(map.points.size());
  for (const MapPoint& p : map.points) points_in_map.push_back(p.position);
  const double on_model = FractionNearModel(points_in_map, r.cad_from_map, scene,
                                            o.map_on_model_distance_m, o.map_on_model_points);
  return CheckMapOnModel(on_model, o.min_map_on_model_fraction, o.map_on_model_distance_m,
                         clicks.cad_points, clicks.pixels, cam, cam0_from_cad);
}

}  // namespace

Result<RegistrationClicks> ReadClicksJson(const std::filesystem::path& file) {
  auto text = ReadFileBytes(file);
  if (!text) return text.error();
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return Error{file.string() + ": not valid JSON"};
  if (j.contains("clicks")) j = j["clicks"];  // a whole ground_truth.json
  RegistrationClicks c;
  try {
    if (j.contains("keyframe") && j["keyframe"].is_string()) {
      c.image = j["keyframe"].get<std::string>();
    } else if (j.contains("keyframe") && !j["keyframe"].is_number_integer()) {
      return Error{file.string() +
                   ": \"keyframe\" must be an integer keyframe id or an image name"};
    } else {
      c.keyframe = j.value("keyframe", std::int64_t{0});
    }
    if (j.contains("image")) {
      if (!j["image"].is_string() || j["image"].get<std::string>().empty())
        return Error{file.string() + ": \"image\" must be the clicked keyframe's image name"};
      c.image = j["image"].get<std::string>();
    }
    if (!j.contains("keyframe") && !j.contains("image"))
      return Error{file.string() +
                   ": name the clicked keyframe: \"keyframe\": ID or \"image\": NAME"};
    const auto& pts = j.at("cad_points");
    const auto& px = j.at("pixels");
    if (pts.size() != 4 || px.size() != 4)
      return Error{file.string() + ": expected exactly 4 cad_points and 4 pixels"};
    for (int i = 0; i < 4; ++i) {
      c.cad_points[i] = {pts[i].at(0).get<double>(), pts[i].at(1).get<double>(),
                         pts[i].at(2).get<double>()};
      c.pixels[i] = {px[i].at(0).get<double>(), px[i].at(1).get<double>()};
      if (!c.cad_points[i].allFinite() || !c.pixels[i].allFinite())
        return Error{file.string() + ": click " + std::to_string(i + 1) + " is not finite"};
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{file.string() + ": malformed clicks (" + e.what() + ")"};
  }
  return c;
}

Status WriteClicksJson(const RegistrationClicks& c, const std::filesystem::path& file) {
  nlohmann::json j;
  j["keyframe"] = c.keyframe;
  if (!c.image.empty()) j["image"] = c.image;
  j["cad_points"] = nlohmann::json::array();
  j["pixels"] = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    j["cad_points"].push_back({c.cad_points[i].x(), c.cad_points[i].y(), c.cad_points[i].z()});
    j["pixels"].push_back({c.pixels[i].x(), c.pixels[i].y()});
  }
  return WriteFileAtomic(file, j.dump(2) + "\n");
}

Result<std::int64_t> ResolveClickedKeyframe(const RegistrationClicks& c, const SlamMap& map) {
  auto some = [&map]() {
    std::string names;
    for (std::size_t k = 0; k < map.keyframes.size() && k < 3; ++k)
      names += (k ? ", " : "") + std::to_string(map.keyframes[k].id) + " (" +
               map.keyframes[k].image + ")";
    return " (the map has " + std::to_string(map.keyframes.size()) + " keyframes: " + names +
           (map.keyframes.size() > 3 ? ", ..." : "") + ")";
  };
  if (c.image.empty()) {
    if (map.FindKeyframe(c.keyframe)) return c.keyframe;
    return Error{"the clicks name keyframe " + std::to_string(c.keyframe) +
                 ", which the map does not have" + some()};
  }
  for (const Keyframe& k : map.keyframes)
    if (k.image == c.image) return k.id;
  const std::string wanted = std::filesystem::path(c.image).filename().string();
  std::vector<std::int64_t> found;
  for (const Keyframe& k : map.keyframes)
    if (std::filesystem::path(k.image).filename().string() == wanted) found.push_back(k.id);
  if (found.size() == 1) return found.front();
  if (found.size() > 1)
    return Error{"the clicks name image " + c.image + ", and " + std::to_string(found.size()) +
                 " keyframes have that file name: give its path as the map stores it"};
  return Error{"the clicks name image " + c.image + ", which no keyframe of the map shows" +
               some()};
}

RegistrationReport RegisterMap(const RegistrationInput& in, const RegistrationOptions& o) {
  RegistrationReport r;
  r.method = o.method;
  const auto t_total = Clock::now();
  auto fail = [&r](const std::string& message) {
    r.success = false;
    r.message = message;
    return r;
  };
  if (const Status s = o.Check(); !s) return fail(s.error().message);
  const SlamMap& whole = *in.map;
  if (whole.keyframes.size() < 2)
    return fail("the map has fewer than 2 keyframes: registration needs two");
  // Keyframe 0 is the clicked one; the second is chosen by overlap below.
  const Result<std::int64_t> clicked = ResolveClickedKeyframe(in.clicks, whole);
  if (!clicked) return fail(clicked.error().message);
  ClickedView view;
  if (const Status s = SelectClickedView(whole, *clicked, r, view); !s)
    return fail(s.error().message);
  const SlamMap& map = *view.map;
  const Keyframe& kf0 = *view.keyframe;
  const Camera* cam = view.camera;
  if (const Status s = CheckClicks(in.clicks, *cam, kf0.id); !s) return fail(s.error().message);
  if (const std::string bad = CheckSpread(in.clicks, o); !bad.empty()) return fail(bad);

  // 1. The first keyframe's pose in the CAD frame (P3P + fourth point + refinement).
  auto t = Clock::now();
  r.first_keyframe_pose =
      EstimatePoseFromFour(*cam, in.clicks.pixels, in.clicks.cad_points, o.pose);
  r.timings_ms["p3p"] = Ms(t);
  if (!r.first_keyframe_pose.success)
    return fail("first keyframe pose: " + r.first_keyframe_pose.message);

  // 2. The second keyframe, chosen by overlap, and NCC matches of the four clicks in it along the
  // epipolar curves, chosen among their peaks by the CAD quadrilateral (second_view.hpp).
  t = Clock::now();
  auto image0 = LoadGrayImage(in.images_dir / kf0.image);
  if (!image0) return fail(image0.error().message);
  if (image0->width != cam->width || image0->height != cam->height)
    return fail((in.images_dir / kf0.image).string() + ": image size does not match the camera");
  r.timings_ms["load_images"] = Ms(t);
  t = Clock::now();
  const SecondViewChoice choice = ChooseSecondView(SecondViewInputFor(in, map, kf0, *image0, o),
                                                   o.second_view, o.ncc, o.triangulation);
  r.second_view_candidates = choice.candidates;
  r.timings_ms["ncc"] = Ms(t);
  if (!choice.ok) return fail(choice.message);
  const Keyframe& kf1 = *map.FindKeyframe(choice.candidates[choice.chosen].keyframe);
  r.keyframe1 = kf1.id;
  r.matches = choice.matches;
  r.triangulated = choice.triangulated;
  r.peak_used = choice.peak_used;

  // 3. The four corners triangulated in the SLAM frame (by the choice above), and 4. Horn's
  // similarity on them: the paper's alignment.
  if (!AlignPaper(in.clicks, r))
    return fail(
        "the four points are degenerate (collinear or coincident): click four corners of one face");

  // 5. Beyond the paper: refine against every map point and both keyframes' clicks.
  if (o.method == "refined" || o.compute_both) {
    t = Clock::now();
    r.refine = RefineCadFromMap(RefineInputFor(in, map, kf0, *cam, kf1, r), r.cad_from_map_paper,
                                o.refine);
    r.timings_ms["refine"] = Ms(t);
    if (o.method == "refined") {
      if (!r.refine.success) return fail("refinement: " + r.refine.message);
      r.cad_from_map = r.refine.cad_from_map;
    }
  }
  if (const std::string bad = CheckAlignment(in.clicks, kf0, *cam, map, *in.cad, r, o);
      !bad.empty())
    return fail(bad);
  r.timings_ms["total"] = Ms(t_total);
  r.success = true;
  return r;
}

}  // namespace plumbline
