// Do two keyframes agree on what a wall looks like? Pairs of registered keyframes compared through
// the model: a grid of one keyframe's pixels is cast onto the model, and around each hit a small
// grid on the surface is projected into both images and compared by NCC (the best over a small
// search in the surface plane, so that centimetres of pose error do not count). Private to
// src/metric/ (keyframe_check.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline::view_consistency {

struct Options {
  int samples_per_keyframe = 48;   // pixels cast onto the model per keyframe (an 8-column grid)
  int neighbours = 8;              // other keyframes compared per point, nearest centres first
  double max_view_angle_deg = 40;  // between the two viewing rays at the point
  int patch_radius = 5;            // 11 x 11 samples on the surface
  double sample_spacing_px = 4;    // in the first keyframe's full-resolution pixels
  int search_radius = 4;           // grid steps searched in each surface direction
  int threads = 0;  // keyframes compared at once; 0 = every hardware thread (at most 8)

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// One keyframe pair's comparisons: the NCC of each compared point.
using PairScores = std::map<std::pair<std::size_t, std::size_t>, std::vector<double>>;

// A keyframe's image at half resolution, held as the sum of each 2x2 block: exact for 8-bit images
// (sums 0..1020) in half the memory of floats (the large preset's 400 keyframes held 3.3 GB as
// floats). value(x, y) is the block's mean, the same float the mean of the four floats gives.
struct HalfImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> sums;  // row-major

  bool empty() const { return sums.empty(); }
  float value(std::size_t index) const { return 0.25f * static_cast<float>(sums[index]); }
  bool Contains(double x, double y, double margin) const {
    return x >= margin && y >= margin && x <= width - 1 - margin && y <= height - 1 - margin;
  }
};

// `images`: every keyframe's image at half resolution (index-aligned with the map's keyframes; an
// empty image is skipped). Pairs are keyed (smaller index, larger index).
PairScores ComparePairs(const SpatialDatabase& db, const std::vector<HalfImage>& images,
                        const Options& options);

// Half resolution by 2x2 blocks (pixel (i, j) covers full-resolution pixels 2i..2i+1); each
// intensity is rounded to an integer first (LoadGrayImage's are integers already).
HalfImage HalfResolution(const GrayImage& image);

}  // namespace plumbline::view_consistency
