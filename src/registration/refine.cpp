#include "plumbline/registration/refine.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <thread>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "point_to_plane_cost.hpp"

namespace plumbline {
namespace {

// Parameters: log scale, rotation (Eigen quaternion storage x y z w), translation.

// A clicked CAD point reprojected into a keyframe whose pose is known in the map frame:
// x_cam = cam_from_map * map_from_cad * X; projection is scale-free, so map units are fine.
struct ClickReprojection {
  Eigen::Vector3d x_cad;
  Eigen::Vector2d pixel;
  Rigid3d cam_from_map;
  Camera camera;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* log_s, const T* q_xyzw, const T* t, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_xyzw);
    const Eigen::Matrix<T, 3, 1> t_v = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    const Eigen::Matrix<T, 3, 1> p_map =
        ceres::exp(-log_s[0]) * (q.conjugate() * (x_cad.cast<T>() - t_v));
    const Eigen::Matrix<T, 3, 1> p =
        cam_from_map.rotation.cast<T>() * p_map + cam_from_map.translation.cast<T>();
    if (p.z() <= T(0)) return false;
    T u, v;
    camera.PixelFromNormalized(T(p.x() / p.z()), T(p.y() / p.z()), &u, &v);
    r[0] = (u - T(pixel.x())) * T(inv_sigma);
    r[1] = (v - T(pixel.y())) * T(inv_sigma);
    return true;
  }
};

// A known map-to-CAD correspondence: (cad_from_map * a - b) / sigma.
struct AnchorResidual {
  Eigen::Vector3d in_map, in_cad;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* log_s, const T* q_xyzw, const T* t, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_xyzw);
    const Eigen::Matrix<T, 3, 1> t_v = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    const Eigen::Matrix<T, 3, 1> p = ceres::exp(log_s[0]) * (q * in_map.cast<T>()) + t_v;
    for (int i = 0; i < 3; ++i) r[i] = (p[i] - T(in_cad[i])) * T(inv_sigma);
    return true;
  }
};

double ClickRms(const RefineInput& in, const Sim3d& cad_from_map, const Rigid3d& cam_from_map,
                const std::array<Eigen::Vector2d, 4>& pixels) {
  if (!in.camera) return 0;  // no clicks
  const Rigid3d cam_from_cad = TransformPose(cam_from_map, cad_from_map);
  double sum = 0;
  for (int i = 0; i < 4; ++i) {
    const auto px = in.camera->Project(cam_from_cad * in.cad_points[i]);
    sum += px ? (*px - pixels[i]).squaredNorm() : 1e12;
  }
  return std::sqrt(sum / 4);
}

// A fixed-seed subset keeps the cost bounded at site scale and the result reproducible.
std::vector<int> Subset(size_t n, int max_points, std::uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (static_cast<int>(order.size()) > max_points) {
    std::mt19937_64 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(max_points);
    std::sort(order.begin(), order.end());
  }
  return order;
}

// Per-point inverse sigma: surface_sigma at the median reference depth, proportional to depth
// (monocular points are uncertain in proportion to it); surface_sigma alone without depths.
std::vector<double> InverseSigmas(const RefineInput& in, const RefineOptions& o,
                                  const std::vector<int>& order) {
  std::vector<double> inv_sigma(order.size(), 1.0 / o.surface_sigma_m);
  if (in.reference_depth.size() == in.points_in_map.size()) {
    std::vector<double> depths;
    for (int idx : order) depths.push_back(in.reference_depth[idx]);
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    const double median = depths[depths.size() / 2];
    for (size_t k = 0; k < order.size(); ++k) {
      const double d = in.reference_depth[order[k]];
      if (d > 0 && median > 0) inv_sigma[k] = median / (d * o.surface_sigma_m);
    }
  }
  return inv_sigma;
}

// The CAD surface closest to each point of `order` under `current`, within `gate`. The queries
// are independent and thread-safe: they are split over the threads.
std::vector<std::optional<SurfacePoint>> ClosestSurfaces(const RefineInput& in,
                                                         const std::vector<int>& order,
                                                         const Sim3d& current, double gate,
                                                         int threads) {
  std::vector<std::optional<SurfacePoint>> closest(order.size());
  std::vector<std::thread> pool;
  for (int th = 0; th < threads; ++th)
    pool.emplace_back([&, th]() {
      for (size_t k = th; k < order.size(); k += threads)
        closest[k] = in.scene->Closest(current * in.points_in_map[order[k]], gate);
    });
  for (auto& p : pool) p.join();
  return closest;
}

// The parameter blocks of one refinement: log scale, quaternion coefficients, translation.
struct SimParameters {
  double* log_s;
  double* q;
  double* t;
  // The robust losses, one of each shared by every residual (the problem does not own them):
  // a loss per residual was a tenth of the refinement in allocations alone.
  ceres::LossFunction* cauchy;
  ceres::LossFunction* tukey;
};

// Adds a point-to-plane residual for every point that found a surface; returns how many.
int AddSurfaceResiduals(ceres::Problem& problem, const RefineInput& in, const RefineOptions& o,
                        const std::vector<int>& order,
                        const std::vector<std::optional<SurfacePoint>>& closest,
                        const std::vector<double>& inv_sigma, bool late, const SimParameters& x) {
  int residuals = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const int idx = order[k];
    const auto& s = closest[k];
    if (!s || s->normal.isZero()) continue;
    problem.AddResidualBlock(
        // n . (cad_from_map * p_map - q) / sigma: point-to-plane against the surface found last.
        new refine_detail::PointToPlaneCost(
            {in.points_in_map[idx], s->point, s->normal, inv_sigma[k]}),
        // Cauchy while far; a redescending Tukey loss once close, so that systematic as-built
        // deviations (reveals of windows built wider) stop pulling instead of pulling weakly.
        late ? x.tukey : x.cauchy, x.log_s, x.q, x.t);
    ++residuals;
  }
  return residuals;
}

// Adds the anchors and the reprojections of the four clicked CAD points in keyframes 0 and 1.
void AddClickResiduals(ceres::Problem& problem, const RefineInput& in, const RefineOptions& o,
                       const SimParameters& x) {
  for (std::size_t i = 0; i < in.anchors_in_map.size(); ++i)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<AnchorResidual, 3, 1, 4, 3>(new AnchorResidual{
            in.anchors_in_map[i], in.anchors_in_cad[i], 1.0 / in.anchors_sigma_m}),
        x.cauchy, x.log_s, x.q, x.t);
  if (!in.camera) return;  // no clicks
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 4; ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<ClickReprojection, 2, 1, 4, 3>(new ClickReprojection{
              in.cad_points[i], k == 0 ? in.pixels0[i] : in.pixels1[i],
              k == 0 ? in.cam0_from_map : in.cam1_from_map,
              k == 0 || !in.camera1 ? *in.camera : *in.camera1, 1.0 / o.click_sigma_px}),
          x.cauchy, x.log_s, x.q, x.t);
}

// Uncertainty of the parameters at the solution (Gauss-Newton covariance of the robustified
// problem, residuals in units of their sigma), into the report's sigmas when Ceres computes it.
void EstimateUncertainty(ceres::Problem& problem, const SimParameters& x, RefineReport& report) {
  ceres::Covariance::Options co;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {x.log_s, x.log_s}, {x.q, x.q}, {x.t, x.t}};
  if (covariance.Compute(blocks, &problem)) {
    double var_log_s = 0;
    covariance.GetCovarianceBlock(x.log_s, x.log_s, &var_log_s);
    double cov_q[9], cov_t[9];
    covariance.GetCovarianceBlockInTangentSpace(x.q, x.q, cov_q);
    covariance.GetCovarianceBlock(x.t, x.t, cov_t);
    report.scale_sigma_rel = std::sqrt(std::max(0.0, var_log_s));
    // The quaternion manifold's tangent is half the rotation vector.
    const Eigen::Map<const Eigen::Matrix3d> cq(cov_q), ct(cov_t);
    report.rotation_sigma_deg = 2.0 * std::sqrt(std::max(0.0, cq.trace())) * 180 / M_PI;
    report.translation_sigma_m = std::sqrt(std::max(0.0, ct.trace()));
  }
}

// The report's fit statistics at report.cad_from_map: surface distances of the points of `order`
// (median, inliers within 3 sigma and their RMS) and the clicks' reprojection RMS.
void MeasureFit(const RefineInput& in, const RefineOptions& o, const std::vector<int>& order,
                RefineReport& report) {
  std::vector<double> distances;
  for (int idx : order) {
    const auto s = in.scene->Closest(report.cad_from_map * in.points_in_map[idx], 1.0);
    distances.push_back(s ? s->distance : 1.0);
  }
  std::vector<double> sorted = distances;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  report.median_surface_distance_m = sorted[sorted.size() / 2];
  double sum_sq = 0;
  for (double d : distances)
    if (d < 3 * o.surface_sigma_m) sum_sq += d * d, ++report.inliers;
  report.rms_inlier_distance_m = report.inliers ? std::sqrt(sum_sq / report.inliers) : 0;
  report.click_rms_px_keyframe0 = ClickRms(in, report.cad_from_map, in.cam0_from_map, in.pixels0);
  report.click_rms_px_keyframe1 = ClickRms(in, report.cad_from_map, in.cam1_from_map, in.pixels1);
}

// One coarse-to-fine ICP run from `initial` on the points `order`.
RefineReport RefineOnce(const RefineInput& in, const Sim3d& initial, const RefineOptions& o,
                        const std::vector<int>& order, int n_outer, bool covariance_at_end,
                        int threads, double min_log_s, double max_log_s) {
  RefineReport report;
  report.points_used = static_cast<int>(order.size());
  if (order.size() < 10) {
    report.message = "too few map points to refine against the model";
    return report;
  }

  double log_s = std::log(initial.scale);
  Eigen::Quaterniond q = initial.rotation.normalized();
  Eigen::Vector3d t = initial.translation;
  n_outer = std::max(1, n_outer);
  const std::vector<double> inv_sigma = InverseSigmas(in, o, order);
  for (int outer = 0; outer < n_outer; ++outer) {
    const double gate =
        o.initial_gate_m * std::pow(o.final_gate_m / o.initial_gate_m,
                                    n_outer > 1 ? double(outer) / (n_outer - 1) : 1.0);
    const Sim3d current(std::exp(log_s), q, t);
    // A diverged estimate must not reach the query threads (Closest checks its input and throws).
    if (!std::isfinite(current.scale) || !current.translation.allFinite() ||
        !q.coeffs().allFinite()) {
      report.message = "the refinement diverged (non-finite estimate)";
      return report;
    }
    const bool late = outer >= n_outer - o.tukey_iterations;
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    ceres::CauchyLoss cauchy(1.0);
    ceres::TukeyLoss tukey(o.tukey_sigmas);
    const SimParameters x{&log_s, q.coeffs().data(), t.data(), &cauchy, &tukey};
    const std::vector<std::optional<SurfacePoint>> closest =
        ClosestSurfaces(in, order, current, gate, threads);
    const int residuals = AddSurfaceResiduals(problem, in, o, order, closest, inv_sigma, late, x);
    AddClickResiduals(problem, in, o, x);
    if (residuals < 10) {
      report.message = "the map points are not near the CAD model's surfaces (only " +
                       std::to_string(residuals) + " within " + std::to_string(gate).substr(0, 4) +
                       " m): is the initial alignment right?";
      return report;
    }
    problem.SetManifold(x.q, new ceres::EigenQuaternionManifold);
    // Point-to-plane residuals alone are minimised by shrinking the whole map onto one surface;
    // the scale stays within the searched range of the clicked estimate.
    problem.SetParameterLowerBound(&log_s, 0, min_log_s);
    problem.SetParameterUpperBound(&log_s, 0, max_log_s);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.solver_iterations;
    so.num_threads = threads;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    report.outer_iterations = outer + 1;
    if (!summary.IsSolutionUsable()) {
      report.message = "the refinement did not converge: " + summary.message;
      return report;
    }
    if (covariance_at_end && outer == n_outer - 1) EstimateUncertainty(problem, x, report);
  }
  report.cad_from_map = Sim3d(std::exp(log_s), q.normalized(), t);
  MeasureFit(in, o, order, report);
  report.success = true;
  return report;
}

}  // namespace

RefineReport RefineCadFromMap(const RefineInput& in, const Sim3d& initial, const RefineOptions& o) {
  if (Status s = o.Check(); !s) {
    RefineReport refused;
    refused.message = s.error().message;
    return refused;
  }
  PLUMBLINE_CHECK(in.scene, "RefineInput needs a scene");
  PLUMBLINE_CHECK(in.camera || !in.anchors_in_map.empty(), "RefineInput needs clicks or anchors");
  PLUMBLINE_CHECK(in.anchors_in_map.size() == in.anchors_in_cad.size() && in.anchors_sigma_m > 0,
                  "RefineInput's anchors: one CAD point per map point, a positive sigma");
  // Scale starts about the anchor: the anchor keeps its CAD position, scale varies.
  std::vector<double> factors = {1.0};
  if (o.scale_search_range > 0 && o.scale_search_step > 0)
    for (double f = o.scale_search_step; f <= o.scale_search_range + 1e-12;
         f += o.scale_search_step)
      factors.insert(factors.end(), {1.0 + f, 1.0 - f});
  std::vector<RefineReport> trial(factors.size());
  // The scale may move 5 % beyond the searched range, no further.
  const double margin = std::max(0.0, o.scale_search_range) + 0.05;
  const double min_log_s = std::log(initial.scale * std::max(1e-6, 1 - margin));
  const double max_log_s = std::log(initial.scale * (1 + margin));
  if (factors.size() > 1) {
    const std::vector<int> search = Subset(in.points_in_map.size(), o.search_points, o.seed + 1);
    const Eigen::Vector3d anchor_cad = initial * in.anchor_in_map;
    auto run = [&](size_t i) {
      const double s = initial.scale * factors[i];
      const Sim3d start(s, initial.rotation,
                        anchor_cad - s * (initial.rotation * in.anchor_in_map));
      trial[i] =
          RefineOnce(in, start, o, search, o.search_iterations, false, 1, min_log_s, max_log_s);
    };
    std::vector<std::thread> pool;
    const size_t threads = std::max(1, o.threads);
    for (size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t]() {
        for (size_t i = t; i < factors.size(); i += threads) run(i);
      });
    for (auto& th : pool) th.join();
  }
  // The start whose brief refinement put the most points on surfaces (ties: lower RMS).
  size_t best = 0;
  for (size_t i = 1; i < trial.size(); ++i) {
    if (!trial[i].success) continue;
    if (!trial[best].success || trial[i].inliers > trial[best].inliers ||
        (trial[i].inliers == trial[best].inliers &&
         trial[i].rms_inlier_distance_m < trial[best].rms_inlier_distance_m))
      best = i;
  }
  const Sim3d start =
      factors.size() > 1 && trial[best].success ? trial[best].cad_from_map : initial;
  const std::vector<int> order = Subset(in.points_in_map.size(), o.max_points, o.seed);
  if (order.size() < 10) {
    RefineReport r;
    r.message = "too few map points to refine against the model";
    return r;
  }
  // The chosen start has converged on the search subset: the full run needs no 2 m gate.
  RefineOptions full = o;
  if (factors.size() > 1 && trial[best].success)
    full.initial_gate_m = std::max(o.final_gate_m, 0.5);
  RefineReport report = RefineOnce(in, start, full, order, o.outer_iterations, true,
                                   std::max(1, o.threads), min_log_s, max_log_s);
  report.scale_starts = static_cast<int>(factors.size());
  report.chosen_scale_factor = factors[best];
  return report;
}

}  // namespace plumbline
