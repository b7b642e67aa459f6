// The stages of AlignViews (view_alignment.hpp), each a function of its own: the patches to
// measure on (view_alignment_patches.cpp: footprints -> pairs -> patches), the shift measured on
// each patch (view_alignment.cpp) and the one least-squares solve over all measurements
// (view_alignment_solve.cpp). Private to src/texture/.
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "plumbline/cad/visibility.hpp"
#include "view_alignment.hpp"

namespace plumbline::texture_detail::alignment {

constexpr int kCellsPerPatch = 4;  // footprint grid: a patch spans 4 x 4 cells

// A plane's rectangle in the CAD frame: plane point (x, y) (metres, x right, y down) is At(x, y).
struct PlaneFrame {
  Eigen::Vector3d origin, right, down, outward;
  Eigen::Vector3d At(double x, double y) const { return origin + x * right + y * down; }
};

// Whether view v sees the facade surface at plane point p: on the outer side within cos_min, inside
// the image by margin_px, and the first CAD hit on its ray near p (neither occluded nor looking
// into an opening, whose glass and reveals lie off the plane and move with parallax).
bool SeesSurface(const RayCaster& scene, const KeyframeView& v, const PlaneFrame& f,
                 const Eigen::Vector3d& p, double cos_min, double margin_px);

// The sampling every patch shares, from the options.
struct PatchGeometry {
  double cos_min = 1;  // of the largest view angle measured on
  double sample = 0;   // plane metres between patch samples: half a texel
  int n = 0;           // samples along a patch side
  double patch_m = 0;  // patch side, plane metres
  double cell = 0;     // footprint cell side, plane metres
};
PatchGeometry PatchGeometryOf(const TextureOptions& options);

// A patch of a pair of views to measure on.
struct Job {
  int plane = -1;         // into the planes measured on
  int u = -1, v = -1;     // into views
  double x0 = 0, y0 = 0;  // plane metres, top-left
};

// One accepted measurement: O_u(x) ~ O_v(x + s) at plane point x.
struct Measurement {
  int u = -1, v = -1;
  Eigen::Vector2d s_m = Eigen::Vector2d::Zero();  // plane metres (x right, y down)
  Eigen::Vector2d px_u = Eigen::Vector2d::Zero(),
                  px_v = Eigen::Vector2d::Zero();  // the centre's pixels
  Eigen::Matrix2d Jinv_u = Eigen::Matrix2d::Identity(),
                  Jinv_v = Eigen::Matrix2d::Identity();  // d plane / d pixel
  double pixels_per_m = 1;
};

// A coarse grid over a plane's rectangle and which of its cells each candidate view sees on the
// surface.
struct Footprints {
  int nx = 0, ny = 0;     // cells across and down
  double cell = 0;        // cell side, plane metres
  double ox = 0, oy = 0;  // the grid's top-left, plane metres (centred in the rectangle)
  std::vector<std::vector<std::uint8_t>> seen;  // [index into plane.keyframes][cy * nx + cx]
};

// The patches to measure on over all planes with plane >= 0 and enough area, and (appended to
// *frames, indexed by Job::plane) the frames of the planes measured on. views: per keyframe.
std::vector<Job> PlanJobs(const RayCaster& scene, const std::vector<KeyframeView>& views,
                          const std::vector<TexturePlane>& planes, const TextureOptions& options,
                          const PatchGeometry& geometry, std::vector<PlaneFrame>* frames);

// The footprint grid of plane with cells of `cell` metres, seen left empty.
Footprints FootprintGrid(const TexturePlane& plane, double cell);

// Fills fp->seen: per candidate view of plane, the cells whose centres it sees on the surface.
void MarkSeenCells(const RayCaster& scene, const std::vector<KeyframeView>& views,
                   const TexturePlane& plane, const PlaneFrame& f, double cos_min, int threads,
                   Footprints* fp);

// The pairs (a < b, indices into plane.keyframes) to measure: each view with its most-overlapping
// partner in each direction, then the most-overlapping of the rest up to `partners`.
std::set<std::pair<int, int>> ChoosePairs(const Footprints& fp, int partners);

// Up to `count` patches of the pair (a, b) as (cells both see, cx, cy) with (cx, cy) the patch's
// top-left cell: the best first, then each the farthest from those chosen.
std::vector<std::array<int, 3>> ChoosePatches(const Footprints& fp, int a, int b, int count);

// The least-squares solution over one pass's measurements.
struct Solution {
  std::vector<int> slot;         // per keyframe: its parameter block, -1 when not measured
  int slots = 0;                 // parameter blocks
  Eigen::VectorXd theta;         // slots * dim parameters (shift x, y; then scale, roll)
  std::vector<char> keep;        // per measurement: not dropped as an outlier
  std::vector<double> residual;  // per measurement, image pixels
};

// Solves J_v^-1 e_v(p_v) - J_u^-1 e_u(p_u) = s + J_v^-1 c_v(p_v) - J_u^-1 c_u(p_u) for every
// measurement (c: the corrections it was measured with), rows scaled to image pixels, with a
// weak prior on every parameter; then once more without the outliers. dim: 2 (shift) or 4
// (similarity).
Solution SolveCorrections(const std::vector<Measurement>& all, const ViewCorrections& corrections,
                          int keyframe_count, int dim);

}  // namespace plumbline::texture_detail::alignment
