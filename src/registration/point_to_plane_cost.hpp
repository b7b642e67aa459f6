// The refinement's point-to-plane residual (src/registration/refine.cpp) with its Jacobian written
// out: r = n . (exp(log_s) (q * p) + t - c) / sigma for a map point p, the surface point c found
// for it and that surface's normal n. Ceres' automatic differentiation of the same expression
// (PointToPlane below, kept as the definition and for the test) was a third of a registration;
// tests/registration/refine_test.cpp checks that the two agree.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace plumbline::refine_detail {

// q * p as Eigen computes it for the quaternion stored x y z w (Eigen's _transformVector:
// p + 2w (u x p) + 2 u x (u x p), u = (x, y, z)), for any q: the manifold keeps q of unit
// length, but the Jacobian is of this formula, which is what is evaluated.
struct PointToPlane {
  Eigen::Vector3d p_map, q_cad, n_cad;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* log_s, const T* q_xyzw, const T* t, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_xyzw);
    const Eigen::Matrix<T, 3, 1> p = ceres::exp(log_s[0]) * (q * p_map.cast<T>().eval()) +
                                     Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    r[0] = n_cad.cast<T>().dot(p - q_cad.cast<T>()) * T(inv_sigma);
    return true;
  }
};

class PointToPlaneCost : public ceres::SizedCostFunction<1, 1, 4, 3> {
 public:
  explicit PointToPlaneCost(const PointToPlane& f) : f_(f) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double s = std::exp(parameters[0][0]);
    const double* q = parameters[1];
    const double* t = parameters[2];
    const Eigen::Vector3d u(q[0], q[1], q[2]);
    const double w = q[3];
    const Eigen::Vector3d& v = f_.p_map;
    const Eigen::Vector3d uv = 2.0 * u.cross(v);
    const Eigen::Vector3d rotated = v + w * uv + u.cross(uv);
    const Eigen::Vector3d p = s * rotated + Eigen::Vector3d(t[0], t[1], t[2]);
    const double k = f_.inv_sigma;
    const Eigen::Vector3d& n = f_.n_cad;
    residuals[0] = n.dot(p - f_.q_cad) * k;
    if (!jacobians) return true;
    if (jacobians[0]) jacobians[0][0] = k * s * n.dot(rotated);
    if (jacobians[1]) {
      // d rotated / d u = -2w [v]x + 2 (u v^T + (u . v) I - 2 v u^T); d rotated / d w = uv.
      Eigen::Matrix3d v_cross;
      v_cross << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
      const Eigen::Matrix3d d_u =
          -2.0 * w * v_cross + 2.0 * (u * v.transpose() + u.dot(v) * Eigen::Matrix3d::Identity() -
                                      2.0 * v * u.transpose());
      const Eigen::RowVector3d n_du = (k * s) * n.transpose() * d_u;
      jacobians[1][0] = n_du[0];
      jacobians[1][1] = n_du[1];
      jacobians[1][2] = n_du[2];
      jacobians[1][3] = k * s * n.dot(uv);
    }
    if (jacobians[2])
      for (int i = 0; i < 3; ++i) jacobians[2][i] = k * n[i];
    return true;
  }

 private:
  PointToPlane f_;
};

}  // namespace plumbline::refine_detail
