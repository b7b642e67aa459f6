// The first keyframe's pose from four clicked correspondences (paper §5.1): Lambda Twist P3P on
// each of the four triplets, the held-out point choosing among the up to 16 hypotheses, then
// Levenberg-Marquardt on the reprojection error of all four points through the distorted camera.
#include "plumbline/registration/pose_from_four.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "plumbline/registration/click_checks.hpp"
#include "plumbline/registration/p3p.hpp"

namespace plumbline {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

using Residuals = Eigen::Matrix<double, 8, 1>;
using Jacobian = Eigen::Matrix<double, 8, 6>;

// Largest |cross| over the triplets of four points, relative to their extent squared: zero when
// all four lie on one line (any three of them on a line is fine, the other triplets still work).
template <class V>
double Spread(const std::array<V, 4>& p) {
  double extent = 0, area = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) extent = std::max(extent, (p[i] - p[j]).norm());
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int k = j + 1; k < 4; ++k) {
        const V u = p[j] - p[i], v = p[k] - p[i];
        if constexpr (V::RowsAtCompileTime == 2)
          area = std::max(area, std::abs(u.x() * v.y() - u.y() * v.x()));
        else
          area = std::max(area, u.cross(v).norm());
      }
  return extent > 0 ? area / (extent * extent) : 0;
}

// d pixel / d p_in_cam for the OpenCV distortion model documented in camera.hpp.
Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Camera& cam, const Vector3d& p) {
  const double iz = 1.0 / p.z(), x = p.x() * iz, y = p.y() * iz;
  const double r2 = x * x + y * y;
  const double rad = 1 + r2 * (cam.k1 + r2 * (cam.k2 + r2 * cam.k3));
  const double drad = cam.k1 + r2 * (2 * cam.k2 + 3 * cam.k3 * r2);  // d rad / d r2
  Eigen::Matrix2d dd;                                                // d (x_d, y_d) / d (x, y)
  dd << rad + 2 * x * x * drad + 2 * cam.p1 * y + 6 * cam.p2 * x,
      2 * x * y * drad + 2 * cam.p1 * x + 2 * cam.p2 * y,
      2 * x * y * drad + 2 * cam.p1 * x + 2 * cam.p2 * y,
      rad + 2 * y * y * drad + 6 * cam.p1 * y + 2 * cam.p2 * x;
  Eigen::Matrix<double, 2, 3> dxy;
  dxy << iz, 0, -x * iz, 0, iz, -y * iz;
  return Eigen::Vector2d(cam.fx, cam.fy).asDiagonal() * dd * dxy;
}

// Reprojection residuals in pixels; false when a point is not in front of the camera.
bool Residual(const Camera& cam, const Rigid3d& pose, const std::array<Vector2d, 4>& px,
              const std::array<Vector3d, 4>& X, Residuals* r, Jacobian* J = nullptr) {
  for (int i = 0; i < 4; ++i) {
    const Vector3d p = pose * X[i];
    const auto proj = cam.Project(p);
    if (!proj) return false;
    r->segment<2>(2 * i) = *proj - px[i];
    if (J) {
      // Left perturbation pose <- (Exp(ω) R, t + δ): d p = −[R X]× ω + δ.
      const Vector3d RX = p - pose.translation;
      Matrix3d dp_dw;
      dp_dw << 0, RX.z(), -RX.y(), -RX.z(), 0, RX.x(), RX.y(), -RX.x(), 0;
      const auto dpix = ProjectionJacobian(cam, p);
      J->block<2, 3>(2 * i, 0) = dpix * dp_dw;
      J->block<2, 3>(2 * i, 3) = dpix;
    }
  }
  return true;
}

// Levenberg-Marquardt with Marquardt's diagonal scaling; a step is taken only when it lowers
// the cost and keeps all points in front, so the result is never worse than the P3P start.
Rigid3d RefineLM(const Camera& cam, Rigid3d pose, const std::array<Vector2d, 4>& px,
                 const std::array<Vector3d, 4>& X, int iterations) {
  Residuals r;
  Jacobian J;
  if (!Residual(cam, pose, px, X, &r, &J)) return pose;
  double cost = r.squaredNorm(), mu = 1e-3;
  for (int it = 0; it < iterations && cost > 1e-26; ++it) {
    const Eigen::Matrix<double, 6, 6> H = J.transpose() * J;
    const Eigen::Matrix<double, 6, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> A = H;
      A.diagonal() += mu * H.diagonal().cwiseMax(1e-12);
      const Eigen::Matrix<double, 6, 1> step = -A.ldlt().solve(g);
      const Vector3d w = step.head<3>();
      const Eigen::Quaterniond dq(
          Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Vector3d::UnitX()));
      const Rigid3d candidate(dq * pose.rotation, pose.translation + step.tail<3>());
      Residuals r_new;
      if (Residual(cam, candidate, px, X, &r_new) && r_new.squaredNorm() < cost) {
        // Converged when the cost stalls or the step is at rounding level of the pose.
        const bool converged =
            cost - r_new.squaredNorm() < 1e-10 * cost ||
            (w.norm() < 1e-10 && step.tail<3>().norm() < 1e-10 * (1 + pose.translation.norm()));
        pose = candidate, r = r_new, cost = r.squaredNorm();
        mu = std::max(mu * 0.1, 1e-12);
        improved = true;
        if (converged)
          it = iterations;
        else
          Residual(cam, pose, px, X, &r, &J);
      } else {
        mu *= 10;
      }
    }
    if (!improved) break;
  }
  return pose;
}

struct Hypothesis {
  Rigid3d pose;
  int held_out = 0;
  double held_out_px = INFINITY;
  double max_px = INFINITY;  // over all four points; behind-camera points measured mirrored
  int behind = -1;           // a point behind the camera, or −1
};

Hypothesis Score(const Camera& cam, const Rigid3d& pose, int held_out,
                 const std::array<Vector2d, 4>& px, const std::array<Vector3d, 4>& X) {
  Hypothesis h{pose, held_out};
  h.max_px = 0;
  for (int i = 0; i < 4; ++i) {
    Vector3d p = pose * X[i];
    if (!(p.z() > 0)) h.behind = i, p = -p;  // the ray through the click, walked backwards
    const auto proj = cam.Project(p);
    const double e = proj ? (*proj - px[i]).norm() : INFINITY;
    h.max_px = std::max(h.max_px, e);
    if (i == held_out) h.held_out_px = e;
  }
  return h;
}

// Why four correspondences cannot fix a pose (not finite, coincident, or the CAD points on one
// line), for the user; empty when they can.
std::string CheckCorrespondences(const std::array<Vector2d, 4>& pixels,
                                 const std::array<Vector3d, 4>& points_in_cad) {
  for (int i = 0; i < 4; ++i)
    if (!pixels[i].allFinite() || !points_in_cad[i].allFinite())
      return "correspondence " + std::to_string(i + 1) + " is not finite";
  double extent = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      extent = std::max(extent, (points_in_cad[i] - points_in_cad[j]).norm());
  if (extent == 0) return "coincident points: the four CAD points are one point";
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const std::string pair = std::to_string(i + 1) + " and " + std::to_string(j + 1);
      if ((points_in_cad[i] - points_in_cad[j]).norm() <= 1e-6 * extent)
        return "coincident points: CAD points " + pair + " are the same point";
      if ((pixels[i] - pixels[j]).norm() < 0.5)
        return "coincident points: clicks " + pair + " are on the same pixel";
    }
  if (Spread(points_in_cad) < 1e-6)
    return "collinear points: the four CAD points lie on one line; pick corners that span an area";
  return "";
}

// Every triplet's P3P solutions, scored by the point it left out (and all four).
std::vector<Hypothesis> AllHypotheses(const Camera& camera, const std::array<Vector3d, 4>& bearings,
                                      const std::array<Vector2d, 4>& pixels,
                                      const std::array<Vector3d, 4>& points_in_cad) {
  std::vector<Hypothesis> hypotheses;
  std::vector<Rigid3d> solutions;
  for (int held_out = 0; held_out < 4; ++held_out) {
    std::array<Vector3d, 3> b, x;
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != held_out) b[k] = bearings[i], x[k++] = points_in_cad[i];
    solutions.clear();
    SolveP3P(b, x, &solutions);
    for (const Rigid3d& s : solutions)
      hypotheses.push_back(Score(camera, s, held_out, pixels, points_in_cad));
  }
  return hypotheses;
}

// The hypotheses worth refining, best predictor first. The paper's rule: those that predict their
// held-out point within the limit. Refining each of them on all four points and keeping the
// lowest cost (rather than refining only the best predictor) avoids ending in the mirrored local
// minimum of a planar target.
std::vector<const Hypothesis*> Candidates(const std::vector<Hypothesis>& in_front, double limit,
                                          bool* fallback) {
  std::vector<const Hypothesis*> candidates;
  for (const Hypothesis& h : in_front)
    if (h.max_px <= limit) candidates.push_back(&h);
  // Fallback: under click noise a small, nearly frontal window puts the true pose near a double
  // root of P3P, and the noise can turn that pair of solutions complex for every triplet, so that
  // no exact hypothesis predicts the fourth point. Refining every hypothesis on all four points
  // recovers it; the limit then applies to the refined residuals instead.
  *fallback = candidates.empty();
  if (*fallback)
    for (const Hypothesis& h : in_front) candidates.push_back(&h);
  // Best predictor first: another candidate replaces it only at a clearly lower cost, so that
  // when several converge to the same minimum the reported one is the paper's choice.
  std::sort(candidates.begin(), candidates.end(),
            [](const Hypothesis* a, const Hypothesis* b) { return a->max_px < b->max_px; });
  return candidates;
}

// The candidate whose refinement on all four points has the lowest cost; chosen is null when no
// refinement kept the points in front.
struct Refined {
  const Hypothesis* chosen = nullptr;
  Rigid3d pose;
  Residuals r;
  double max_px = INFINITY;  // largest residual of the four
};
Refined RefineBest(const Camera& camera, const std::vector<const Hypothesis*>& candidates,
                   const std::array<Vector2d, 4>& pixels,
                   const std::array<Vector3d, 4>& points_in_cad, int iterations) {
  Refined best;
  double best_cost = INFINITY;
  for (const Hypothesis* h : candidates) {
    const Rigid3d pose = RefineLM(camera, h->pose, pixels, points_in_cad, iterations);
    Residuals rh;
    if (!Residual(camera, pose, pixels, points_in_cad, &rh)) continue;  // LM keeps points in front
    if (rh.squaredNorm() < best_cost * (1 - 1e-6) - 1e-12) {
      best_cost = rh.squaredNorm(), best.chosen = h, best.pose = pose, best.r = rh;
      best.max_px = 0;
      for (int i = 0; i < 4; ++i)
        best.max_px = std::max(best.max_px, best.r.segment<2>(2 * i).norm());
    }
  }
  return best;
}

}  // namespace

PoseFromFourReport EstimatePoseFromFour(const Camera& camera,
                                        const std::array<Eigen::Vector2d, 4>& pixels,
                                        const std::array<Eigen::Vector3d, 4>& points_in_cad,
                                        const PoseFromFourOptions& options) {
  PoseFromFourReport report;
  const auto fail = [&](const std::string& message) {
    report.success = false;
    report.message = message;
    return report;
  };
  if (Status s = options.Check(); !s) return fail(s.error().message);
  if (const std::string bad = camera.Validate(); !bad.empty())
    return fail("invalid camera: " + bad);
  if (const std::string bad = CheckCorrespondences(pixels, points_in_cad); !bad.empty())
    return fail(bad);

  std::array<Vector3d, 4> bearings;
  std::array<Vector2d, 4> normalized;
  for (int i = 0; i < 4; ++i) {
    normalized[i] = camera.NormalizedFromPixel(pixels[i]);
    bearings[i] = normalized[i].homogeneous().normalized();
  }
  if (Spread(normalized) < 1e-6)
    return fail("collinear points: the four clicks lie on one image line");

  const std::vector<Hypothesis> hypotheses = AllHypotheses(camera, bearings, pixels, points_in_cad);
  report.p3p_solutions = static_cast<int>(hypotheses.size());
  if (hypotheses.empty())
    return fail("no hypothesis explains the points: P3P found no pose for any three of them");

  const auto by_error = [](const Hypothesis& a, const Hypothesis& b) {
    return a.max_px < b.max_px;
  };
  const double limit = options.max_fourth_point_error_px;
  std::vector<Hypothesis> in_front;
  for (const Hypothesis& h : hypotheses)
    if (h.behind < 0) in_front.push_back(h);
  const auto best_any = std::min_element(hypotheses.begin(), hypotheses.end(), by_error);
  const auto best_in_front = std::min_element(in_front.begin(), in_front.end(), by_error);
  const bool front_explains = best_in_front != in_front.end() && best_in_front->max_px <= limit;
  if (!front_explains && best_any->behind >= 0 && best_any->max_px <= limit) {
    // The clicks are explained, but only by a pose with a CAD point behind the camera.
    report.cam_from_cad = best_any->pose;
    return fail("points behind the camera: the pose that fits the clicks puts CAD point " +
                std::to_string(best_any->behind + 1) + " behind the camera; check the points");
  }
  if (in_front.empty())
    return fail(
        "points behind the camera: every P3P hypothesis puts a CAD point behind the camera");

  bool fallback = false;
  const std::vector<const Hypothesis*> candidates = Candidates(in_front, limit, &fallback);
  const Refined best =
      RefineBest(camera, candidates, pixels, points_in_cad, options.refine_iterations);
  if (best.chosen == nullptr || (fallback && !(best.max_px <= limit))) {
    const Hypothesis& h = *best_in_front;
    report.cam_from_cad = h.pose;
    report.fourth_point_error_px = h.held_out_px;
    std::ostringstream s;
    s << "no hypothesis explains the fourth point: the best of " << hypotheses.size()
      << " P3P poses, from the other three, reprojects the corner of "
      << ClickName(h.held_out, pixels[h.held_out]) << " " << h.held_out_px << " px from it, and "
      << best.max_px << " px after refining on all four (limit " << limit
      << " px); check the click order";
    return fail(s.str());
  }
  report.fourth_point_error_px = best.chosen->held_out_px;
  report.cam_from_cad = best.pose;
  for (int i = 0; i < 4; ++i) report.residuals_px[i] = best.r.segment<2>(2 * i).norm();
  report.rms_px = std::sqrt(best.r.squaredNorm() / 4);
  report.success = true;
  return report;
}

}  // namespace plumbline
