// Sequential RANSAC plane fitting (paper section 5.3), see plumbline/planes/plane_fit.hpp.
//
// Each round: propose the plane with the most votes (plane_search.cpp), collect every remaining
// point within the threshold, refine the plane by least squares (PCA) and collect once more,
// split the voters into connected patches (plane_cluster.cpp), keep each patch of min_inliers or
// more as a plane fitted to its own points, and remove all voters from the search. Voters in
// smaller patches become outliers rather than going back: they lie on a plane already found and
// would only be proposed again (and a plane made only of scraps would loop forever).
#include "plumbline/planes/plane_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>
#include <sstream>

#include "plane_cluster.hpp"
#include "plane_search.hpp"
#include "plumbline/util/result.hpp"
#include "point_pool.hpp"
#include "worker_pool.hpp"

namespace plumbline {
namespace {

using planes_detail::PcaPlane;
using planes_detail::PlaneF;
using planes_detail::PointPool;
using planes_detail::SearchResult;
using planes_detail::WorkerPool;

// The least-squares plane of one patch, in the input frame and in double; nullopt when the patch
// is a line or a point (its spread across its second axis is below the distance threshold), for
// which any plane through it would fit equally well.
std::optional<Plane> FinishPlane(const std::vector<Eigen::Vector3d>& points,
                                 std::vector<int> members, double threshold, WorkerPool& workers) {
  const PcaPlane pca = planes_detail::FitPcaPoints(points, members, workers);
  if (!pca.ok || std::sqrt(pca.eigenvalues[1]) < threshold) return std::nullopt;
  Plane plane;
  plane.normal = pca.normal;
  // A fixed sign (largest component positive) so that equal inputs give equal planes.
  Eigen::Index axis;
  plane.normal.cwiseAbs().maxCoeff(&axis);
  if (plane.normal[axis] < 0) plane.normal = -plane.normal;
  plane.offset = -plane.normal.dot(pca.centroid);
  // Residuals and bounds per fixed chunk, combined in chunk order (thread-count free).
  const int n = static_cast<int>(members.size());
  const int chunks = (n + planes_detail::kChunk - 1) / planes_detail::kChunk;
  std::vector<double> sum_sq(chunks, 0.0);
  std::vector<Eigen::AlignedBox3d> box(chunks);
  workers.Run(chunks, [&](int c) {
    double s = 0;
    Eigen::AlignedBox3d b;
    for (int k = c * planes_detail::kChunk, end = std::min(n, k + planes_detail::kChunk); k < end;
         ++k) {
      const Eigen::Vector3d& p = points[members[k]];
      const double r = plane.normal.dot(p) + plane.offset;
      s += r * r;
      b.extend(p);
    }
    sum_sq[c] = s;  // once per task: neighbouring slots share a cache line
    box[c] = b;
  });
  double total = 0;
  for (int c = 0; c < chunks; ++c) {
    total += sum_sq[c];
    plane.bounds.extend(box[c]);
  }
  plane.rms_m = std::sqrt(total / n);
  plane.inliers = std::move(members);
  return plane;
}

// The original indices of each patch's points, patch by patch in voter order.
std::vector<std::vector<int>> PatchMembers(const PointPool& pool, const std::vector<int>& voters,
                                           const std::vector<int>& label, int patches) {
  std::vector<int> patch_size(patches, 0);
  for (const int l : label) ++patch_size[l];
  std::vector<std::vector<int>> members(patches);
  for (int c = 0; c < patches; ++c) members[c].reserve(patch_size[c]);
  for (std::size_t k = 0; k < voters.size(); ++k)
    members[label[k]].push_back(pool.index[voters[k]]);
  return members;
}

// Points of one round's patches that became no plane, for the report's message.
struct PatchCounts {
  int scraps = 0;      // in patches below min_inliers (or past max_planes)
  int degenerate = 0;  // in line-like patches
};

// Appends to `planes` the plane of each patch large enough (while max_planes allows), in patch
// order; the other patches' points are counted.
void KeepPatches(const std::vector<Eigen::Vector3d>& points, std::vector<std::vector<int>> members,
                 const PlaneFitOptions& options, WorkerPool& workers, std::vector<Plane>* planes,
                 PatchCounts* counts) {
  for (std::vector<int>& m : members) {
    const int size = static_cast<int>(m.size());
    if (size < options.min_inliers || static_cast<int>(planes->size()) >= options.max_planes) {
      counts->scraps += size;
      continue;
    }
    std::optional<Plane> p =
        FinishPlane(points, std::move(m), options.distance_threshold_m, workers);
    if (p) {
      planes->push_back(std::move(*p));
    } else {
      counts->degenerate += size;
    }
  }
}

// The planes into the report, largest first (ties keep discovery order, so the order is as
// deterministic as the search), with each point's plane and the outlier count.
void AssignPoints(std::vector<Plane> planes, PlaneFitReport* report) {
  std::stable_sort(planes.begin(), planes.end(), [](const Plane& a, const Plane& b) {
    return a.inliers.size() > b.inliers.size();
  });
  for (std::size_t p = 0; p < planes.size(); ++p)
    for (const int i : planes[p].inliers) report->point_plane[i] = static_cast<int>(p);
  report->outliers =
      static_cast<int>(std::count(report->point_plane.begin(), report->point_plane.end(), -1));
  report->planes = std::move(planes);
}

}  // namespace

PlaneFitReport FitPlanes(const std::vector<Eigen::Vector3d>& points,
                         const PlaneFitOptions& options) {
  const Status valid = options.Check();
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  const auto start = std::chrono::steady_clock::now();
  const float threshold = static_cast<float>(options.distance_threshold_m);
  PlaneFitReport report;
  report.point_plane.assign(points.size(), -1);

  WorkerPool workers(options.threads);
  PointPool pool = planes_detail::MakePool(points, workers);
  std::mt19937_64 rng(options.seed);
  std::vector<Plane> planes;
  // Buffers reused from round to round.
  std::vector<int> voters, label;
  planes_detail::ClusterScratch scratch;
  int rounds = 0;
  PatchCounts counts;
  std::string stop;
  for (;;) {
    if (static_cast<int>(planes.size()) >= options.max_planes) {
      stop = "max_planes reached";
      break;
    }
    if (pool.size() < options.min_inliers || pool.size() < 3) {
      stop = "fewer than min_inliers points left";
      break;
    }
    const SearchResult found = planes_detail::SearchPlane(pool, options, rng, workers);
    if (found.status == SearchResult::Status::kDegenerate) {
      stop = "the remaining points are collinear or coincident";
      break;
    }
    if (found.status == SearchResult::Status::kTooSmall) {
      stop = "no plane with min_inliers votes";
      break;
    }
    ++rounds;
    // Least squares on all the proposal's voters, then the voters of the refined plane.
    PlaneF plane = found.plane;
    const PcaPlane pca = planes_detail::FitPcaWithin(pool, plane, threshold, workers);
    if (pca.ok) plane = planes_detail::ToPlaneF(pca);
    planes_detail::CollectWithin(pool, plane, threshold, workers, &voters);
    if (static_cast<int>(voters.size()) < options.min_inliers) {
      stop = "no plane with min_inliers points";
      break;
    }

    int patches = 0;
    planes_detail::ClusterInPlane(pool, voters, plane, options.cluster_tolerance_m, workers,
                                  scratch, &label, &patches);
    KeepPatches(points, PatchMembers(pool, voters, label, patches), options, workers, &planes,
                &counts);
    pool.Remove(voters, workers);
  }

  AssignPoints(std::move(planes), &report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream msg;
  msg << report.planes.size() << " planes from " << points.size() << " points, " << report.outliers
      << " outliers (" << counts.scraps << " in patches below min_inliers, " << counts.degenerate
      << " on line-like patches), " << rounds << " rounds; stopped: " << stop;
  report.message = msg.str();
  return report;
}

}  // namespace plumbline
