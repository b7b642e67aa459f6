// Lambda Twist P3P (Persson & Nordberg, ECCV 2018), written from the paper's equations. Steps
// [1]-[6] follow the order of the paper's derivation of the method.
//
// [1] Unknowns are the depths Λ = (λ1, λ2, λ3) with λ_i y_i = R x_i + t. Rigidity gives per pair
//       λ_i² + λ_j² − 2 b_ij λ_i λ_j = a_ij,   b_ij = y_i·y_j,  a_ij = |x_i − x_j|²,
//     i.e. Λᵀ M_ij Λ = a_ij. Eliminating the a_ij leaves two homogeneous conics
//       D1 = a23 M12 − a12 M23,   D2 = a23 M13 − a13 M23,   Λᵀ D1 Λ = Λᵀ D2 Λ = 0.
// [2] The pencil D1 + γ D2 has a degenerate member: det(D1 + γ D2) = 0 is a cubic in γ.
// [3] That member D0 is rank 2 and indefinite; its eigen-decomposition factors Λᵀ D0 Λ = 0 into a
//     pair of planes through the origin.
// [4] Each plane cut with the other conic gives at most two rays; each ray is scaled by the a_ij
//     and kept when all three λ are positive.
// [5] The λ are polished by Gauss-Newton on the three rigidity equations.
// [6] The pose follows from the three points expressed in both frames.
#include "plumbline/registration/p3p.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace plumbline {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// Thresholds on scale-free quantities (distances normalised by the largest side).
constexpr double kCoincidentSq = 1e-14;  // |xi − xj|² / max a: a side 1e-7 of the longest
constexpr double kCollinear = 1e-10;     // |(x2−x1)×(x3−x1)| / max a: twice the relative area
constexpr double kParallelBearings = 1e-10;  // |yi × yj| for unit bearings

// Real roots x of x³ + a x² + b x + c (Cardano / trigonometric form, then Newton-polished on the
// undepressed polynomial so that the shift by a/3 costs no accuracy).
int RealRootsOfMonicCubic(double a, double b, double c, double roots[3]) {
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double disc = 0.25 * q * q + p * p * p / 27.0;
  int n = 0;
  if (disc > 0) {
    // One real root; pick the cube root without cancellation, the other term from u·v = −p/3.
    const double u = std::cbrt(-0.5 * q - std::copysign(std::sqrt(disc), q));
    roots[n++] = (u != 0 ? u - p / (3.0 * u) : 0.0) - a / 3.0;
  } else if (p == 0) {
    roots[n++] = -a / 3.0;
  } else {
    const double r = std::sqrt(-p / 3.0);
    const double cos_phi = std::clamp(-q / (2.0 * r * r * r), -1.0, 1.0);
    const double phi = std::acos(cos_phi);
    for (int k = 0; k < 3; ++k)
      roots[n++] = 2.0 * r * std::cos((phi + 2.0 * M_PI * k) / 3.0) - a / 3.0;
  }
  for (int i = 0; i < n; ++i) {
    double x = roots[i];
    double f = ((x + a) * x + b) * x + c;
    for (int it = 0; it < 4 && f != 0; ++it) {
      const double df = (3.0 * x + 2.0 * a) * x + b;
      if (df == 0) break;
      const double x_new = x - f / df;
      const double f_new = ((x_new + a) * x_new + b) * x_new + c;
      if (!(std::abs(f_new) < std::abs(f))) break;
      x = x_new;
      f = f_new;
    }
    roots[i] = x;
  }
  return n;
}

// Real roots of det(μ1 D1 + μ2 D2) = c0 μ1³ + c1 μ1² μ2 + c2 μ1 μ2² + c3 μ2³ as homogeneous pairs
// (μ1, μ2). The paper solves in γ = μ2/μ1; working projectively keeps a root at γ = ∞ (D2 itself
// degenerate) and huge γ well conditioned: we divide by whichever of c0, c3 is larger.
int PencilRoots(double c0, double c1, double c2, double c3, Vector2d mu[3]) {
  const double scale = std::max({std::abs(c0), std::abs(c1), std::abs(c2), std::abs(c3)});
  if (scale == 0) return 0;
  if (std::max(std::abs(c0), std::abs(c3)) <= 1e-14 * scale) {
    // Both D1 and D2 are degenerate; the third member solves c1 μ1 + c2 μ2 = 0.
    mu[0] = {1, 0};
    mu[1] = {0, 1};
    mu[2] = {c2, -c1};
    return 3;
  }
  double r[3];
  if (std::abs(c3) >= std::abs(c0)) {
    const int n = RealRootsOfMonicCubic(c2 / c3, c1 / c3, c0 / c3, r);
    for (int i = 0; i < n; ++i) mu[i] = {1.0, r[i]};
    return n;
  }
  const int n = RealRootsOfMonicCubic(c1 / c0, c2 / c0, c3 / c0, r);  // in ν = μ1/μ2
  for (int i = 0; i < n; ++i) mu[i] = {r[i], 1.0};
  return n;
}

// Rays (α, β) with A α² + 2 B α β + C β² = 0, in the cancellation-free form
// q = −(B + sign(B) √(B² − AC)): the rays are (q, A) and (C, q).
int HomogeneousQuadraticRays(double A, double B, double C, Vector2d rays[2]) {
  const double disc = B * B - A * C;
  if (disc < 0) return 0;
  const double q = -(B + std::copysign(std::sqrt(disc), B));
  if (q != 0) {
    rays[0] = {q, A};
    rays[1] = {C, q};
    return 2;
  }
  if (A == 0 && C != 0)
    rays[0] = {1, 0};
  else if (C == 0 && A != 0)
    rays[0] = {0, 1};
  else
    return 0;  // the form vanishes identically: no isolated rays
  return 1;
}

double NormSq(const Vector3d& v) { return v.squaredNorm(); }

// Unit vector spanning the null space of a rank-2 symmetric matrix: the best-conditioned cross
// product of two of its rows.
Vector3d NullVector(const Matrix3d& D) {
  const Vector3d c[3] = {D.row(0).cross(D.row(1)), D.row(0).cross(D.row(2)),
                         D.row(1).cross(D.row(2))};
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (NormSq(c[i]) > NormSq(c[best])) best = i;
  return c[best].normalized();
}

// The equations' residuals F(Λ) and their Jacobian, for Gauss-Newton (step [5]).
struct Rigidity {
  double a12, a13, a23, b12, b13, b23;
  Vector3d F(const Vector3d& L) const {
    return {L[0] * L[0] + L[1] * L[1] - 2 * b12 * L[0] * L[1] - a12,
            L[0] * L[0] + L[2] * L[2] - 2 * b13 * L[0] * L[2] - a13,
            L[1] * L[1] + L[2] * L[2] - 2 * b23 * L[1] * L[2] - a23};
  }
  Matrix3d J(const Vector3d& L) const {
    Matrix3d j;
    j << 2 * (L[0] - b12 * L[1]), 2 * (L[1] - b12 * L[0]), 0,  //
        2 * (L[0] - b13 * L[2]), 0, 2 * (L[2] - b13 * L[0]),   //
        0, 2 * (L[1] - b23 * L[2]), 2 * (L[2] - b23 * L[1]);
    return j;
  }
};

// Newton steps on the square system F(Λ) = 0; a step is kept only when it lowers |F|, so the
// refinement can never make a root worse (the paper uses a few such iterations).
Vector3d RefineLambdas(const Rigidity& eq, Vector3d L) {
  Vector3d f = eq.F(L);
  for (int it = 0; it < 5 && f.squaredNorm() > 1e-30; ++it) {
    const Matrix3d j = eq.J(L);
    const double det = j.determinant();
    if (!(std::abs(det) > 1e-14)) break;
    const Vector3d L_new = L - j.inverse() * f;
    const Vector3d f_new = eq.F(L_new);
    if (!(f_new.squaredNorm() < f.squaredNorm())) break;
    L = L_new;
    f = f_new;
  }
  return L;
}

// Rotation taking the frame spanned by (p0, p1, p2) in one system to the same triangle in another,
// from Gram-Schmidt frames: always a proper rotation, unlike Y X⁻¹ with slightly inexact λ.
Matrix3d TriangleFrame(const Vector3d& p0, const Vector3d& p1, const Vector3d& p2) {
  const Vector3d e1 = (p1 - p0).normalized();
  const Vector3d e3 = (p1 - p0).cross(p2 - p0).normalized();
  Matrix3d F;
  F << e1, e3.cross(e1), e3;
  return F;
}

// Step [1]: the problem with distances normalised by the longest side (so that every threshold
// is scale-free), its rigidity equations and their two conics D1, D2.
struct NormalisedP3P {
  Vector3d y[3];  // unit bearings
  Rigidity eq{};
  double a_max = 0;  // the longest side squared, which the a_ij were divided by
  Matrix3d D1, D2;
};

// False when the input fixes no pose: non-finite bearings, coincident or collinear points,
// parallel bearings.
bool Normalise(const std::array<Eigen::Vector3d, 3>& bearings_in_cam,
               const std::array<Eigen::Vector3d, 3>& x, NormalisedP3P* n) {
  const Vector3d* y = n->y;
  for (int i = 0; i < 3; ++i) n->y[i] = bearings_in_cam[i].normalized();
  for (int i = 0; i < 3; ++i)
    if (!y[i].allFinite()) return false;
  double a12 = (x[0] - x[1]).squaredNorm(), a13 = (x[0] - x[2]).squaredNorm(),
         a23 = (x[1] - x[2]).squaredNorm();
  const double a_max = std::max({a12, a13, a23});
  if (!(a_max > 0) || !std::isfinite(a_max)) return false;
  a12 /= a_max, a13 /= a_max, a23 /= a_max;
  if (std::min({a12, a13, a23}) < kCoincidentSq) return false;
  if ((x[1] - x[0]).cross(x[2] - x[0]).norm() / a_max < kCollinear) return false;
  if (y[0].cross(y[1]).norm() < kParallelBearings || y[0].cross(y[2]).norm() < kParallelBearings ||
      y[1].cross(y[2]).norm() < kParallelBearings)
    return false;
  n->a_max = a_max;
  n->eq = Rigidity{a12, a13, a23, y[0].dot(y[1]), y[0].dot(y[2]), y[1].dot(y[2])};
  const double b12 = n->eq.b12, b13 = n->eq.b13, b23 = n->eq.b23;
  n->D1 << a23, -a23 * b12, 0, -a23 * b12, a23 - a12, a12 * b23, 0, a12 * b23, -a12;
  n->D2 << a23, 0, -a23 * b13, 0, -a13, a13 * b23, -a23 * b13, a13 * b23, a23 - a13;
  return true;
}

// Step [2]: the degenerate member D0 = μ1 D1 + μ2 D2 of the pencil. The paper takes one root. Any
// real root whose degenerate conic is indefinite (a real plane pair) contains every real
// solution, but a root can be semidefinite (a real conic with complex lines) or nearly so; we keep
// the root whose pair of planes is best separated: score = −σ1σ2 / (σ1² + σ2²) from the
// invariants trace = σ1 + σ2 and E2 = σ1σ2. False when no root gives a real plane pair.
bool DegenerateMember(const Matrix3d& D1, const Matrix3d& D2, Matrix3d* D0, Vector2d* best_mu) {
  // det(D1 + γ D2) by multilinearity in the columns.
  const auto d1 = [&](int k) -> Vector3d { return D1.col(k); };
  const auto d2 = [&](int k) -> Vector3d { return D2.col(k); };
  const double c3 = D2.determinant();
  const double c2 =
      d1(0).dot(d2(1).cross(d2(2))) + d1(1).dot(d2(2).cross(d2(0))) + d1(2).dot(d2(0).cross(d2(1)));
  const double c1 =
      d2(0).dot(d1(1).cross(d1(2))) + d2(1).dot(d1(2).cross(d1(0))) + d2(2).dot(d1(0).cross(d1(1)));
  const double c0 = D1.determinant();
  Vector2d mu[3];
  const int num_roots = PencilRoots(c0, c1, c2, c3, mu);
  double best_score = 0;
  *best_mu = Vector2d(0, 0);
  for (int i = 0; i < num_roots; ++i) {
    const Vector2d m = mu[i] / mu[i].cwiseAbs().maxCoeff();
    const Matrix3d D = m[0] * D1 + m[1] * D2;
    const double tr = D.trace();
    const double e2 = D(0, 0) * D(1, 1) - D(0, 1) * D(0, 1) + D(0, 0) * D(2, 2) -
                      D(0, 2) * D(0, 2) + D(1, 1) * D(2, 2) - D(1, 2) * D(1, 2);
    const double score = e2 < 0 ? -e2 / (tr * tr - 2 * e2) : 0;
    if (score > best_score) best_score = score, *D0 = D, *best_mu = m;
  }
  return best_score > 1e-12;
}

// Steps [3]-[5]: the distinct positive depth triples (at most four, normalised units) on the two
// planes of D0, polished on the rigidity equations. Returns how many.
int DepthsOnPlanes(const NormalisedP3P& n, const Matrix3d& D0, const Vector2d& best_mu,
                   Vector3d lambdas[4]) {
  // Split D0 into its two planes (step [3]): in an orthonormal basis (f1, f2) of the complement of
  // the null vector e3, D0 is a 2x2 indefinite form whose two zero rays span the planes with e3.
  const Vector3d e3 = NullVector(D0);
  const Vector3d f1 = e3.unitOrthogonal();
  const Vector3d f2 = e3.cross(f1);
  Vector2d plane_rays[2];
  const int num_planes =
      HomogeneousQuadraticRays(f1.dot(D0 * f1), f1.dot(D0 * f2), f2.dot(D0 * f2), plane_rays);

  // On each plane Λ = μ e3 + ν w, cut with a pencil member independent of D0 (step [4]).
  const Rigidity& eq = n.eq;
  const Matrix3d D_cut = -best_mu[1] * n.D1 + best_mu[0] * n.D2;
  Matrix3d M_sum;
  M_sum << 2, -eq.b12, -eq.b13, -eq.b12, 2, -eq.b23, -eq.b13, -eq.b23, 2;
  const double a_sum = eq.a12 + eq.a13 + eq.a23;
  int num_lambdas = 0;
  for (int p = 0; p < num_planes; ++p) {
    const Vector3d w = (plane_rays[p][0] * f1 + plane_rays[p][1] * f2).normalized();
    Vector2d rays[2];
    const int num_rays =
        HomogeneousQuadraticRays(e3.dot(D_cut * e3), e3.dot(D_cut * w), w.dot(D_cut * w), rays);
    for (int r = 0; r < num_rays; ++r) {
      Vector3d d = rays[r][0] * e3 + rays[r][1] * w;
      // Scale from the sum of the three rigidity equations: M_sum is positive definite for
      // non-parallel bearings, so this never divides by zero.
      d *= std::sqrt(a_sum / d.dot(M_sum * d));
      if (d.sum() < 0) d = -d;
      if (!(d.minCoeff() > 0)) continue;
      d = RefineLambdas(eq, d);  // step [5]
      if (!(d.minCoeff() > 0) || eq.F(d).norm() > 1e-6) continue;
      bool duplicate = false;
      for (int k = 0; k < num_lambdas; ++k) duplicate |= (lambdas[k] - d).norm() < 1e-9 * d.norm();
      if (!duplicate && num_lambdas < 4) lambdas[num_lambdas++] = d;
    }
  }
  return num_lambdas;
}

}  // namespace

int SolveP3P(const std::array<Eigen::Vector3d, 3>& bearings_in_cam,
             const std::array<Eigen::Vector3d, 3>& points_in_world,
             std::vector<Rigid3d>* solutions) {
  const auto& x = points_in_world;
  NormalisedP3P n;
  if (!Normalise(bearings_in_cam, x, &n)) return 0;
  Matrix3d D0;
  Vector2d best_mu;
  if (!DegenerateMember(n.D1, n.D2, &D0, &best_mu)) return 0;
  Vector3d lambdas[4];
  const int num_lambdas = DepthsOnPlanes(n, D0, best_mu, lambdas);

  // Pose from the three points in both frames (step [6]).
  const Vector3d* y = n.y;
  const Matrix3d F_world = TriangleFrame(x[0], x[1], x[2]);
  const Vector3d x_mean = (x[0] + x[1] + x[2]) / 3.0;
  const double s = std::sqrt(n.a_max);
  for (int k = 0; k < num_lambdas; ++k) {
    const Vector3d P[3] = {s * lambdas[k][0] * y[0], s * lambdas[k][1] * y[1],
                           s * lambdas[k][2] * y[2]};
    const Matrix3d R = TriangleFrame(P[0], P[1], P[2]) * F_world.transpose();
    const Vector3d t = (P[0] + P[1] + P[2]) / 3.0 - R * x_mean;
    solutions->emplace_back(Eigen::Quaterniond(R), t);
  }
  return num_lambdas;
}

}  // namespace plumbline
