#include "plane_search.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace plumbline::planes_detail {
namespace {

constexpr int kInitialSample = 16384;  // enough votes to rank planes of a few % of the pool
constexpr int kMinVotes = 64;          // fewer votes cannot tell a plane from clutter reliably
// Hypotheses scored together: fixed, so that the adaptive stop falls at the same place for any
// thread count; large, because most are rejected within a block or two and waking the workers
// costs more than scoring a few.
constexpr int kBatch = 256;
// The first batch has no best to reject against, so every one of its hypotheses is scored on the
// whole subsample: keep it small.
constexpr int kFirstBatch = 16;
constexpr int kPerTask = 16;      // hypotheses per task: most take a microsecond
constexpr int kFirstBlock = 128;  // early-rejection tests after blocks of points that grow
constexpr int kBlock = 1024;      // to this size
constexpr int kMaxDrawsPerHypothesis = 100;
constexpr int kLocalRefinements = 3;
// sin of the smallest angle a triple may make: flatter triples define no stable plane.
constexpr float kMinSine = 1e-3f;

struct Sample {
  std::vector<float> x, y, z;
  int size() const { return static_cast<int>(x.size()); }
};

// A random subsample of `m` pool points in random order: the prefix of any length is itself a
// random sample, which the early rejection relies on. With replacement while m << pool size
// (cheap, unbiased); a shuffled copy of the whole pool once m reaches half of it.
Sample DrawSample(const PointPool& pool, int m, std::mt19937_64& rng) {
  const int n = pool.size();
  std::vector<int> pick;
  if (2 * m >= n) {
    pick.resize(n);
    for (int i = 0; i < n; ++i) pick[i] = i;
    std::shuffle(pick.begin(), pick.end(), rng);
  } else {
    pick.resize(m);
    std::uniform_int_distribution<int> any(0, n - 1);
    for (int& p : pick) p = any(rng);
  }
  Sample s;
  s.x.resize(pick.size());
  s.y.resize(pick.size());
  s.z.resize(pick.size());
  for (std::size_t k = 0; k < pick.size(); ++k) {
    s.x[k] = pool.x[pick[k]];
    s.y[k] = pool.y[pick[k]];
    s.z[k] = pool.z[pick[k]];
  }
  return s;
}

// The plane through three sample points, or false when they are collinear or coincident.
bool PlaneFromTriple(const Sample& s, int i, int j, int k, PlaneF* out) {
  const Eigen::Vector3f a(s.x[i], s.y[i], s.z[i]);
  const Eigen::Vector3f ab = Eigen::Vector3f(s.x[j], s.y[j], s.z[j]) - a;
  const Eigen::Vector3f ac = Eigen::Vector3f(s.x[k], s.y[k], s.z[k]) - a;
  const Eigen::Vector3f n = ab.cross(ac);
  const float n2 = n.squaredNorm();
  // |ab x ac| = |ab| |ac| sin(angle); a zero-length side makes both sides zero and fails too.
  if (!(n2 > kMinSine * kMinSine * ab.squaredNorm() * ac.squaredNorm())) return false;
  const Eigen::Vector3f u = n / std::sqrt(n2);
  *out = PlaneF{u.x(), u.y(), u.z(), -u.dot(a)};
  return true;
}

// Votes of `plane` on the sample, or -1 once its running count is more than three standard
// deviations below what a plane with the best ratio so far would have collected.
int Score(const Sample& s, const PlaneF& plane, float threshold, double best_ratio) {
  int votes = 0;
  // Blocks of 128, 256, 512, then 1024 points: a hypothesis off every plane is usually dropped
  // after the first 128.
  for (int begin = 0, block = kFirstBlock; begin < s.size();
       begin += block, block = std::min(2 * block, kBlock)) {
    const int end = std::min(s.size(), begin + block);
    votes += CountWithin(s.x.data(), s.y.data(), s.z.data(), begin, end, plane, threshold);
    const double expected = best_ratio * end;
    if (end < s.size() && votes < expected - 3.0 * std::sqrt(expected) - 2.0) return -1;
  }
  return votes;
}

PlaneF RefineOnSample(const Sample& s, const PlaneF& plane, float threshold) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  double n = 0;
  for (int i = 0; i < s.size(); ++i) {
    if (std::fabs(plane.Distance(s.x[i], s.y[i], s.z[i])) > threshold) continue;
    const Eigen::Vector3d p(s.x[i], s.y[i], s.z[i]);
    sum += p;
    ss.noalias() += p * p.transpose();
    n += 1;
  }
  if (n < 3) return plane;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(ss / n - mean * mean.transpose());
  PcaPlane pca;
  pca.normal = eig.eigenvectors().col(0).normalized();
  pca.centroid = mean;
  return pca.normal.allFinite() ? ToPlaneF(pca) : plane;
}

struct SampleBest {
  bool any = false;  // at least one non-degenerate triple was drawn
  PlaneF plane;
  int votes = 0;
  int hypotheses = 0;
};

// Adaptive RANSAC on the sample: batches of triples are drawn in sequence, scored in parallel
// against the best of the previous batches, and reduced in draw order.
SampleBest RansacOnSample(const Sample& s, const PlaneFitOptions& o, std::mt19937_64& rng,
                          WorkerPool& workers) {
  const float threshold = static_cast<float>(o.distance_threshold_m);
  std::uniform_int_distribution<int> any(0, s.size() - 1);
  SampleBest best;
  std::vector<PlaneF> batch;
  std::vector<int> votes;
  int needed = o.max_iterations;
  while (best.hypotheses < needed) {
    const int want =
        std::min(best.hypotheses == 0 ? kFirstBatch : kBatch, needed - best.hypotheses);
    batch.clear();
    for (int draws = 0; static_cast<int>(batch.size()) < want; ++draws) {
      if (draws >= kMaxDrawsPerHypothesis * want) break;
      PlaneF p;
      if (PlaneFromTriple(s, any(rng), any(rng), any(rng), &p)) batch.push_back(p);
    }
    if (batch.empty()) break;  // the sample is (nearly) collinear: no plane to propose
    best.any = true;
    const double best_ratio = static_cast<double>(best.votes) / s.size();
    votes.assign(batch.size(), -1);
    const int count = static_cast<int>(batch.size());
    workers.Run((count + kPerTask - 1) / kPerTask, [&](int t) {
      for (int h = t * kPerTask; h < std::min(count, (t + 1) * kPerTask); ++h)
        votes[h] = Score(s, batch[h], threshold, best_ratio);
    });
    for (std::size_t h = 0; h < batch.size(); ++h) {
      if (votes[h] > best.votes) {
        best.votes = votes[h];
        best.plane = batch[h];
      }
    }
    best.hypotheses += static_cast<int>(batch.size());
    needed = AdaptiveIterations(static_cast<double>(best.votes) / s.size(), o.confidence,
                                o.max_iterations);
  }
  // Local optimisation: a triple's plane is tilted by the noise of its three points; the least-
  // squares plane of its voters usually gathers more votes.
  for (int r = 0; r < kLocalRefinements && best.votes >= 3; ++r) {
    const PlaneF refined = RefineOnSample(s, best.plane, threshold);
    const int v = Score(s, refined, threshold, 0.0);
    if (v < best.votes) break;
    best.votes = v;
    best.plane = refined;
  }
  return best;
}

}  // namespace

int AdaptiveIterations(double inlier_ratio, double confidence, int max_iterations) {
  const double w3 = inlier_ratio * inlier_ratio * inlier_ratio;
  if (w3 <= 0) return max_iterations;
  if (w3 >= 1) return 1;
  const double k = std::ceil(std::log1p(-confidence) / std::log1p(-w3));
  return static_cast<int>(std::clamp(k, 1.0, static_cast<double>(max_iterations)));
}

SearchResult SearchPlane(const PointPool& pool, const PlaneFitOptions& o, std::mt19937_64& rng,
                         WorkerPool& workers) {
  SearchResult result;
  const int n = pool.size();
  if (n < 3 || n < o.min_inliers) return result;
  for (int m = std::min(n, kInitialSample);; m = std::min(n, 4 * m)) {
    const Sample s = DrawSample(pool, m, rng);
    const SampleBest best = RansacOnSample(s, o, rng, workers);
    result.hypotheses += best.hypotheses;
    result.sample_size = s.size();
    result.sample_votes = best.votes;
    result.plane = best.plane;
    if (!best.any) {
      result.status = SearchResult::Status::kDegenerate;
      return result;
    }
    const double v = best.votes, scale = static_cast<double>(n) / s.size();
    if (s.size() == n) {  // the votes are exact
      result.status =
          v >= o.min_inliers ? SearchResult::Status::kFound : SearchResult::Status::kTooSmall;
      return result;
    }
    if (v >= kMinVotes && v * scale >= o.min_inliers) {
      result.status = SearchResult::Status::kFound;
      return result;
    }
    if (v >= kMinVotes && (v + 3.0 * std::sqrt(v)) * scale < o.min_inliers) {
      result.status = SearchResult::Status::kTooSmall;
      return result;
    }
    // Too few votes to decide: look again on a larger subsample.
  }
}

}  // namespace plumbline::planes_detail
