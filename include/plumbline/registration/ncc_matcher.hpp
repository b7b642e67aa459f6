// Normalised cross-correlation of an 11x11 patch around a keyframe-0 click, searched in keyframe
// 1 along the epipolar curve that the SLAM relative pose predicts (paper section 5.2), with a
// sub-pixel peak, a quality score and a clear failure when the best match is weak or ambiguous.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/image/gray_image.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct NccOptions {
  int patch_radius = 5;  // 11x11 patches, as in the paper
  double band_px = 4.0;  // half-width of the search band around the epipolar curve
  // Depth range searched along the click's ray, in map units (0 = from 1e-3 to 1e3 times the
  // baseline). The pipeline narrows it with the depths of map points seen near the click.
  double min_depth = 0, max_depth = 0;
  double min_score = 0.75;         // weaker best peaks are "no match"
  double max_second_ratio = 0.92;  // a second peak this close to the best one is "ambiguous"
  double min_peak_separation_px = 3.0;
  // How many distinct peaks (local maxima at least min_score, min_peak_separation_px apart) to
  // keep in NccMatch::peaks, best first: on a repetitive facade the right one is not always the
  // best, and registration chooses among them by geometry (register.hpp).
  int max_peaks = 3;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// One peak of the NCC score along the epipolar curve, sub-pixel.
struct NccPeak {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double score = -1;
};

struct NccMatch {
  bool ok = false;
  std::string message;                              // why not, for the user
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // in image 1, sub-pixel
  double score = -1;                                // NCC at the best peak (-1..1)
  double second_score = -1;  // best competing peak outside min_peak_separation_px
  int candidates = 0;        // pixels evaluated
  // The distinct peaks scoring at least min_score, best first (pixel and score of peaks[0] are
  // the fields above); filled whether or not the best one is ambiguous.
  std::vector<NccPeak> peaks;
};

// Matches `pixel0` (distorted, image 0) into image 1. cam1_from_cam0 is the relative pose from the
// SLAM map (map units); both images come from `camera`.
NccMatch MatchAlongEpipolar(const GrayImage& image0, const GrayImage& image1, const Camera& camera,
                            const Rigid3d& cam1_from_cam0, const Eigen::Vector2d& pixel0,
                            const NccOptions& options = {});
// The same with image 1 taken by another camera (`camera` is image 0's).
NccMatch MatchAlongEpipolar(const GrayImage& image0, const GrayImage& image1, const Camera& camera,
                            const Camera& camera1, const Rigid3d& cam1_from_cam0,
                            const Eigen::Vector2d& pixel0, const NccOptions& options = {});

// NCC of the (2r+1)^2 patches centred at p0 in image 0 and p1 in image 1 (bilinear); -1 when a
// patch leaves its image or is flat.
double PatchNcc(const GrayImage& image0, const Eigen::Vector2d& p0, const GrayImage& image1,
                const Eigen::Vector2d& p1, int radius);

}  // namespace plumbline
