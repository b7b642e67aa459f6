// Beyond the paper: refinement of cad_from_map with Ceres, starting from Horn's four-point
// similarity, using
//  (a) the reprojection of the clicked CAD points in keyframes 0 and 1, and
//  (b) robust point-to-surface distances of the map points to the CAD model (closest-surface
//      queries on the Embree scene, re-found each outer iteration as in point-to-plane ICP),
// with Cauchy losses so that as-built deviations (windows built wider than designed, points on
// things the model lacks) do not bias it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct RefineOptions {
  int outer_iterations = 6;  // correspondence updates
  int max_points = 15000;    // map points used (a fixed-seed random subset beyond this)
  std::uint64_t seed = 1;
  double initial_gate_m = 2.0;    // correspondences farther than the gate are ignored; the gate
  double final_gate_m = 0.15;     // shrinks geometrically from initial to final
  double surface_sigma_m = 0.02;  // scale of the point-to-plane Cauchy loss (~ map noise)
  double click_sigma_px = 2.0;    // scale of the click reprojection Cauchy loss
  int solver_iterations = 10;     // Ceres iterations per outer iteration
  int tukey_iterations = 3;       // the last outer iterations use Tukey's biweight instead
  double tukey_sigmas = 3.0;      // its cut-off, in surface sigmas
  // Multi-start over scale: the four clicks fix scale only as well as the clicked element was
  // built to plan (windows built 10 % wider give Horn ~5 % scale error, and point-to-plane ICP
  // from there slides along the facades into a wrong minimum). Starts at scale factors
  // 1 +- k * scale_search_step within +-scale_search_range about `anchor_in_map` are each refined
  // briefly on search_points points; the one with the most surface inliers is refined fully.
  double scale_search_range = 0.10;
  double scale_search_step = 0.02;
  int search_points = 800;
  int search_iterations = 5;
  int threads = 2;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct RefineInput {
  // Keyframe 0's camera; null = no clicks (a flight registered through earlier flights, issue
  // 17): the anchors below hold the estimate instead of the click reprojections.
  const Camera* camera = nullptr;
  const Camera* camera1 = nullptr;   // keyframe 1's; null = the same as keyframe 0's
  const RayCaster* scene = nullptr;  // the CAD model
  std::vector<Eigen::Vector3d> points_in_map;
  // Optional, index-aligned: each point's depth in its reference keyframe (map units). Monocular
  // map points are uncertain in proportion to depth, so residuals are weighted by median/depth.
  std::vector<double> reference_depth;
  // Clicked CAD points and their pixels in two keyframes (keyframe 1's from the NCC matcher).
  std::array<Eigen::Vector3d, 4> cad_points;
  std::array<Eigen::Vector2d, 4> pixels0, pixels1;
  Rigid3d cam0_from_map, cam1_from_map;
  // The map point whose CAD position the initial estimate gets right (the clicked element's
  // centre); scale starts are taken about it.
  Eigen::Vector3d anchor_in_map = Eigen::Vector3d::Zero();
  // Known correspondences (map frame -> CAD frame, metres), each a residual
  // |cad_from_map * a - b| / anchors_sigma_m under the Cauchy loss: the camera centres of keyframes
  // posed against earlier flights. Point-to-plane residuals alone slide along the facades.
  std::vector<Eigen::Vector3d> anchors_in_map, anchors_in_cad;
  double anchors_sigma_m = 0.03;
};

struct RefineReport {
  bool success = false;
  std::string message;
  Sim3d cad_from_map;
  int points_used = 0;
  int inliers = 0;  // within 3 sigma of a surface at the end
  double median_surface_distance_m = 0;
  double rms_inlier_distance_m = 0;
  double click_rms_px_keyframe0 = 0, click_rms_px_keyframe1 = 0;
  // One-sigma uncertainties from the Ceres covariance at the solution.
  double scale_sigma_rel = 0, rotation_sigma_deg = 0, translation_sigma_m = 0;
  int outer_iterations = 0;
  int scale_starts = 0;            // starts tried
  double chosen_scale_factor = 1;  // of the start that won, relative to the initial scale
};

RefineReport RefineCadFromMap(const RefineInput& input, const Sim3d& initial_cad_from_map,
                              const RefineOptions& options = {});

}  // namespace plumbline
