// The registration pipeline (paper 5.1-5.2 and the refinement beyond it): four clicks on the CAD
// model and in a keyframe ("keyframe 0") -> its pose (P3P) -> NCC matches in a second keyframe
// chosen by overlap ("keyframe 1", second_view.hpp) ->
// triangulation in the SLAM frame -> Horn's similarity ("paper") -> Ceres refinement ("refined").
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/registration/ncc_matcher.hpp"
#include "plumbline/registration/pose_from_four.hpp"
#include "plumbline/registration/refine.hpp"
#include "plumbline/registration/second_view.hpp"
#include "plumbline/registration/triangulation.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct RegistrationClicks {
  std::int64_t keyframe = 0;  // the keyframe the pixels were clicked in (the paper: the first)
  // Or that keyframe named by its image (Keyframe::image, or just its file name); when set, it
  // decides and `keyframe` is filled from the map (ResolveClickedKeyframe).
  std::string image;
  std::array<Eigen::Vector3d, 4> cad_points;  // corners clicked on the model, CAD frame
  std::array<Eigen::Vector2d, 4> pixels;      // the same corners clicked in the keyframe
};

// Reads the clicks file (docs/registration.md, "The clicks file"): {"keyframe": ID or "image":
// NAME, "cad_points": [[x,y,z] x4], "pixels": [[u,v] x4]} (the `clicks` object of a site's
// ground_truth.json has this shape; a whole ground_truth.json is accepted too). Pixels are
// distorted image pixels (OpenCV convention), CAD points in the model's frame, metres.
Result<RegistrationClicks> ReadClicksJson(const std::filesystem::path& file);
// Writes the clicks in the same format (atomically), naming the keyframe by id and by image.
Status WriteClicksJson(const RegistrationClicks& clicks, const std::filesystem::path& file);
// The id of the clicked keyframe in `map`: by image name when clicks.image is set (the whole
// stored name, else a unique file name), else clicks.keyframe, which the map must have.
// Errors say what the map lacks and name a few keyframes it has.
Result<std::int64_t> ResolveClickedKeyframe(const RegistrationClicks& clicks, const SlamMap& map);

struct RegistrationOptions {
  std::string method = "refined";  // "paper" (Horn on the four triangulated points) or "refined"
  // With method "paper": also run the refinement (for comparison); its failure then only shows
  // in the report's refine.message.
  bool compute_both = false;
  PoseFromFourOptions pose;
  NccOptions ncc;
  TriangulationOptions triangulation;
  RefineOptions refine;
  SecondViewOptions second_view;
  // The NCC search depth range comes from map points seen in keyframe 0 within this radius of
  // each click: [near_factor * min depth, far_factor * max depth].
  double depth_prior_radius_px = 60;
  double depth_prior_near_factor = 0.5, depth_prior_far_factor = 2.0;
  // Refusals of clicks that do not support an alignment (issue 15 item 6, click_checks.hpp), each
  // naming the click; the margins over correct registrations: docs/registration.md, "Faulty
  // clicks". The four clicks, and the four CAD points, must span at least this QuadSpread (0.5
  // for a square; 0: off).
  double min_click_spread = 0.02;
  // After the alignment, every triangulated corner within this fraction of the clicked CAD
  // quadrilateral's size of its CAD corner (infinity: off).
  double max_corner_offset_rel = 0.25;
  // After the alignment, keyframe 0 sees the clicked CAD corners: at most this many of them
  // hidden by the model, stopping corner_occlusion_margin_m short of each (4: off).
  int max_hidden_corners = 2;
  double corner_occlusion_margin_m = 0.05;
  // After the alignment, keyframe 0's image up within this of the model's up axis (180: off).
  double max_image_up_angle_deg = 70;
  // After the alignment, at least this fraction of the map points (every n-th, at most
  // map_on_model_points) within map_on_model_distance_m of the model (0: off).
  double min_map_on_model_fraction = 0.6;
  double map_on_model_distance_m = 0.5;
  int map_on_model_points = 2000;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct RegistrationInput {
  const SlamMap* map = nullptr;
  const RayCaster* cad = nullptr;    // the CAD model's BVH (its model() is the CAD model)
  std::filesystem::path images_dir;  // keyframe image names are relative to it
  RegistrationClicks clicks;
};

struct RegistrationReport {
  bool success = false;
  std::string message;  // for the user, when it failed
  std::string method;
  Sim3d cad_from_map;        // the result of the chosen method
  Sim3d cad_from_map_paper;  // Horn on the four triangulated points (always computed)
  PoseFromFourReport first_keyframe_pose;
  std::int64_t keyframe0 = 0, keyframe1 = 0;
  // The map's parts (map_parts.hpp) and the keyframes of the clicked one, which was registered.
  int map_parts = 1, part_keyframes = 0;
  std::array<NccMatch, 4> matches;  // in keyframe1
  std::array<int, 4> peak_used{};   // which of each corner's NCC peaks (0 = the best)
  // The second keyframes tried, best-ranked first (second_view.hpp); keyframe1 is among them.
  std::vector<SecondViewCandidate> second_view_candidates;
  std::array<Triangulated, 4> triangulated;
  double horn_rms_m = 0;  // of the four points after Horn, CAD frame
  RefineReport refine;
  std::map<std::string, double> timings_ms;
};

// Runs the pipeline. Expected failures (bad clicks, no match, degenerate geometry, unreadable
// image) come back as success = false with a message; nothing is written anywhere.
RegistrationReport RegisterMap(const RegistrationInput& input,
                               const RegistrationOptions& options = {});

// The report as JSON, the shape `plumbline register` prints and a project keeps
// (RegistrationRecord::report_json): method, cad_from_map(s), keyframes, timings, residuals and,
// after a refinement, its "uncertainty" (which the plane measurement reads). docs/registration.md.
std::string RegistrationReportJson(const RegistrationReport& report);

}  // namespace plumbline
