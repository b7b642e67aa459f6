// Where AlignViews measures (view_alignment_stages.hpp): per large plane, a coarse footprint of
// each candidate view, pairs of views with their most-overlapping partners in each direction, and
// one to a few square patches per pair where both see the surface.
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "plumbline/util/parallel.hpp"
#include "view_alignment_stages.hpp"

namespace plumbline::texture_detail::alignment {
namespace {

// Each view's footprint centroid in cells (zero for a view that sees no cell).
std::vector<Eigen::Vector2d> FootprintCentroids(const Footprints& fp) {
  const int m = static_cast<int>(fp.seen.size());
  const int nx = fp.nx, ny = fp.ny;
  std::vector<Eigen::Vector2d> centroid(m, Eigen::Vector2d::Zero());
  for (int a = 0; a < m; ++a) {
    int count = 0;
    for (int i = 0; i < nx * ny; ++i)
      if (fp.seen[a][i]) centroid[a] += Eigen::Vector2d(i % nx, i / nx), ++count;
    if (count) centroid[a] /= count;
  }
  return centroid;
}

// View a's partners (indices into plane.keyframes): the most-overlapping in each direction, then
// the most-overlapping of the rest up to `partners`.
std::vector<int> PartnersOf(const Footprints& fp, const std::vector<Eigen::Vector2d>& centroid,
                            int a, int partners) {
  const int m = static_cast<int>(fp.seen.size());
  const int nx = fp.nx, ny = fp.ny;
  std::vector<std::pair<int, int>> overlap;  // (cells, partner)
  for (int b = 0; b < m; ++b) {
    if (b == a) continue;
    int c = 0;
    for (int i = 0; i < nx * ny; ++i) c += fp.seen[a][i] & fp.seen[b][i];
    if (c >= kCellsPerPatch * kCellsPerPatch) overlap.emplace_back(c, b);
  }
  std::sort(overlap.rbegin(), overlap.rend());
  std::vector<int> chosen;
  std::array<bool, 4> sector_taken{};
  for (const auto& [c, b] : overlap) {
    const Eigen::Vector2d d = centroid[b] - centroid[a];
    const int sector =
        std::abs(d.x()) >= std::abs(d.y()) ? (d.x() >= 0 ? 0 : 2) : (d.y() >= 0 ? 1 : 3);
    if (!sector_taken[sector]) sector_taken[sector] = true, chosen.push_back(b);
  }
  for (const auto& [c, b] : overlap) {
    if (static_cast<int>(chosen.size()) >= std::max(partners, 0)) break;
    if (std::find(chosen.begin(), chosen.end(), b) == chosen.end()) chosen.push_back(b);
  }
  return chosen;
}

// The patch positions on a half-patch lattice where both a and b see at least 3/4 of the cells,
// as (cells, cx, cy).
std::vector<std::array<int, 3>> PatchCandidates(const Footprints& fp, int a, int b) {
  constexpr int kMinCells = kCellsPerPatch * kCellsPerPatch * 3 / 4;
  const int nx = fp.nx, ny = fp.ny;
  std::vector<std::array<int, 3>> candidates;  // (cells, cx, cy)
  for (int cy = 0; cy + kCellsPerPatch <= ny; cy += kCellsPerPatch / 2)
    for (int cx = 0; cx + kCellsPerPatch <= nx; cx += kCellsPerPatch / 2) {
      int c = 0;
      for (int y = cy; y < cy + kCellsPerPatch; ++y)
        for (int x = cx; x < cx + kCellsPerPatch; ++x)
          c += fp.seen[a][y * nx + x] & fp.seen[b][y * nx + x];
      if (c >= kMinCells) candidates.push_back({c, cx, cy});
    }
  return candidates;
}

}  // namespace

Footprints FootprintGrid(const TexturePlane& plane, double cell) {
  Footprints fp;
  fp.cell = cell;
  fp.nx = static_cast<int>(plane.width_m / cell);
  fp.ny = static_cast<int>(plane.height_m / cell);
  // Cells are centred in the rectangle (the remainder split on both sides).
  fp.ox = 0.5 * (plane.width_m - fp.nx * cell);
  fp.oy = 0.5 * (plane.height_m - fp.ny * cell);
  return fp;
}

void MarkSeenCells(const RayCaster& scene, const std::vector<KeyframeView>& views,
                   const TexturePlane& plane, const PlaneFrame& f, double cos_min, int threads,
                   Footprints* fp) {
  const int nx = fp->nx, ny = fp->ny;
  const double cell = fp->cell, ox = fp->ox, oy = fp->oy;
  const int m = static_cast<int>(plane.keyframes.size());
  std::vector<std::vector<std::uint8_t>>& seen = fp->seen;
  seen.assign(m, std::vector<std::uint8_t>(nx * ny, 0));
  ParallelFor(m, threads, [&](int a) {
    const KeyframeView& v = views[plane.keyframes[a]];
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx)
        seen[a][cy * nx + cx] =
            SeesSurface(scene, v, f, f.At(ox + (cx + 0.5) * cell, oy + (cy + 0.5) * cell), cos_min,
                        4)
                ? 1
                : 0;
  });
}

// Partners in each direction (right, down, left, up: where the partner's footprint lies from this
// one's) because keyframes of one pass overlap most, and without the directions the passes would
// never be measured against each other (each pass's shift on the facade left free: 1-2 px between
// passes on the paper site). More partners of the same pass are farther away, seen at a larger
// angle: on the paper site they made the estimate worse (docs).
std::set<std::pair<int, int>> ChoosePairs(const Footprints& fp, int partners) {
  const std::vector<Eigen::Vector2d> centroid = FootprintCentroids(fp);
  std::set<std::pair<int, int>> pairs;
  for (int a = 0; a < static_cast<int>(fp.seen.size()); ++a)
    for (int b : PartnersOf(fp, centroid, a, partners))
      pairs.emplace(std::min(a, b), std::max(a, b));
  return pairs;
}

// The farthest from those chosen because roll and scale need spread.
std::vector<std::array<int, 3>> ChoosePatches(const Footprints& fp, int a, int b, int count) {
  const std::vector<std::array<int, 3>> candidates = PatchCandidates(fp, a, b);
  std::vector<std::array<int, 3>> chosen;
  if (candidates.empty()) return chosen;
  double mx = 0, my = 0;
  for (const auto& c : candidates) mx += c[1], my += c[2];
  mx /= candidates.size(), my /= candidates.size();
  auto best =
      std::max_element(candidates.begin(), candidates.end(), [&](const auto& p, const auto& q) {
        if (p[0] != q[0]) return p[0] < q[0];
        return std::hypot(p[1] - mx, p[2] - my) > std::hypot(q[1] - mx, q[2] - my);
      });
  chosen.push_back(*best);
  while (static_cast<int>(chosen.size()) < count) {
    double farthest = kCellsPerPatch - 0.5;
    const std::array<int, 3>* pick = nullptr;
    for (const auto& c : candidates) {
      double d = 1e9;
      for (const auto& h : chosen) d = std::min(d, std::hypot(c[1] - h[1], c[2] - h[2]));
      if (d > farthest) farthest = d, pick = &c;
    }
    if (!pick) break;
    chosen.push_back(*pick);
  }
  return chosen;
}

std::vector<Job> PlanJobs(const RayCaster& scene, const std::vector<KeyframeView>& views,
                          const std::vector<TexturePlane>& planes, const TextureOptions& options,
                          const PatchGeometry& geometry, std::vector<PlaneFrame>* frames) {
  std::vector<Job> jobs;
  for (const TexturePlane& plane : planes) {
    if (plane.plane < 0 || plane.width_m * plane.height_m < options.align_min_plane_area_m2)
      continue;
    Footprints fp = FootprintGrid(plane, geometry.cell);
    if (fp.nx < kCellsPerPatch || fp.ny < kCellsPerPatch) continue;
    const Eigen::Matrix3d R = plane.cad_from_plane.R();
    const PlaneFrame f{plane.cad_from_plane.translation, R.col(0), R.col(1), plane.outward_normal};
    const int plane_index = static_cast<int>(frames->size());
    frames->push_back(f);
    MarkSeenCells(scene, views, plane, f, geometry.cos_min, options.threads, &fp);
    for (const auto& [a, b] : ChoosePairs(fp, options.align_partners))
      for (const auto& c : ChoosePatches(fp, a, b, options.align_patches_per_pair))
        jobs.push_back({plane_index, plane.keyframes[a], plane.keyframes[b], fp.ox + c[1] * fp.cell,
                        fp.oy + c[2] * fp.cell});
  }
  return jobs;
}

}  // namespace plumbline::texture_detail::alignment
