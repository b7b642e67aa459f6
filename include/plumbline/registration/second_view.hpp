// The second keyframe and the four corner matches in it (paper section 5.2, made robust for maps
// that are not the simulator's and facades that repeat).
//
// The paper matches the four clicked corners into "the second keyframe". A real map's next id is
// not always the best partner (COLMAP numbers images in extraction order; a video's next keyframe
// may barely move), and on a facade of identical windows a corner's NCC curve can peak twice. So:
//  1. candidates are the keyframes sharing the most map points with the clicked one, within a
//     baseline range relative to the scene depth (RankSecondViews);
//  2. in each, every corner keeps up to NccOptions::max_peaks peaks; each combination of peaks is
//     triangulated, and it is consistent when the four points form the clicked CAD quadrilateral
//     up to a similarity (Horn residual relative to the quadrilateral's size);
//  3. candidates vote: a consistent combination is supported by every other candidate that has a
//     consistent combination with the same four points (within agreement_rel of the size). The
//     most supported wins, then the better-ranked candidate, then agreement of its depths with
//     the map points near the clicks, then the smaller residual.
// It refuses only when no candidate has a consistent combination.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "plumbline/registration/ncc_matcher.hpp"
#include "plumbline/registration/triangulation.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct SecondViewOptions {
  int max_candidates = 4;     // keyframes tried
  int min_shared_points = 8;  // fewer shared map points: not a candidate (when any has more)
  // Baseline over the median depth of the clicked keyframe's points: below, depth is poorly fixed;
  // above, the view has changed too much for an 11x11 patch.
  double min_baseline_ratio = 0.02, max_baseline_ratio = 1.0;
  double max_quad_residual_rel = 0.05;  // Horn RMS over the CAD quadrilateral's size
  double agreement_rel = 0.05;          // two solutions agree: every corner within this x size
  Status Check() const;
};

struct SecondViewCandidate {
  std::int64_t keyframe = 0;
  int shared_points = 0;
  double baseline_ratio = 0;     // baseline / median depth of the clicked keyframe's points
  int combinations = 0;          // peak combinations triangulated
  bool consistent = false;       // some combination forms the CAD quadrilateral
  double quad_residual_rel = 0;  // of its best consistent combination
  int support = 0;               // other candidates whose solutions agree with it
  std::string message;           // why it failed, when it did
};

// The candidates for the clicked keyframe, best first: shared map points, then baseline within
// the options' range. Falls back to keyframes by shared points alone, then to capture-order
// neighbours, when a map has no observations to count. Never contains kf0.
std::vector<SecondViewCandidate> RankSecondViews(const SlamMap& map, std::int64_t kf0,
                                                 const SecondViewOptions& options = {});

struct SecondViewInput {
  const SlamMap* map = nullptr;
  std::int64_t keyframe0 = 0;
  const GrayImage* image0 = nullptr;
  std::filesystem::path images_dir;
  std::array<Eigen::Vector2d, 4> pixels0;     // the clicks in keyframe 0
  std::array<Eigen::Vector3d, 4> cad_points;  // the same corners on the model
  // Per corner, the NCC depth range from map points near the click (0 = none) and the median
  // depth of those points (0 = none), keyframe-0 camera, map units.
  std::array<double, 4> min_depth{}, max_depth{}, prior_depth{};
};

struct SecondViewChoice {
  bool ok = false;
  std::string message;
  std::vector<SecondViewCandidate> candidates;
  std::size_t chosen = 0;                    // index into candidates when ok
  std::array<NccMatch, 4> matches;           // in the chosen keyframe; pixel = the peak used
  std::array<Triangulated, 4> triangulated;  // map frame
  std::array<int, 4> peak_used{};            // index into matches[i].peaks; 0 = the best peak
};

SecondViewChoice ChooseSecondView(const SecondViewInput& input, const SecondViewOptions& options,
                                  const NccOptions& ncc, const TriangulationOptions& triangulation);

}  // namespace plumbline
