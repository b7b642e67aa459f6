// Rigid and similarity transforms named by the frames they connect.
//
// Convention (as COLMAP geometry/rigid3.h), written once here for the whole project:
//   b_from_a is the transform that maps a point expressed in frame a into frame b:
//     Rigid3d:  x_in_b = R * x_in_a + t
//     Sim3d:    x_in_b = s * R * x_in_a + t
//   Composition reads right to left: c_from_a = c_from_b * b_from_a.
//   Quaternions are Hamilton, stored and serialised as (w, x, y, z). Units are metres.
//   Cameras: x right, y down, z forward; a keyframe pose is cam_from_world; its centre in the world
//   is -R^T t.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace plumbline {

struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& q, const Eigen::Vector3d& t)
      : rotation(q.normalized()), translation(t) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_in_a) const {
    return rotation * x_in_a + translation;
  }
  Rigid3d inverse() const {
    const Eigen::Quaterniond q_inv = rotation.conjugate();
    return Rigid3d(q_inv, -(q_inv * translation));
  }
  Eigen::Matrix3d R() const { return rotation.toRotationMatrix(); }
  // [R | t] as a 3x4 matrix.
  Eigen::Matrix<double, 3, 4> matrix() const {
    Eigen::Matrix<double, 3, 4> m;
    m << R(), translation;
    return m;
  }
  // For a cam_from_world pose: the camera centre in the world frame.
  Eigen::Vector3d Center() const { return -(rotation.conjugate() * translation); }
};

// c_from_a = c_from_b * b_from_a.
inline Rigid3d operator*(const Rigid3d& c_from_b, const Rigid3d& b_from_a) {
  return Rigid3d(c_from_b.rotation * b_from_a.rotation,
                 c_from_b.rotation * b_from_a.translation + c_from_b.translation);
}

struct Sim3d {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Sim3d() = default;
  Sim3d(double s, const Eigen::Quaterniond& q, const Eigen::Vector3d& t)
      : scale(s), rotation(q.normalized()), translation(t) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_in_a) const {
    return scale * (rotation * x_in_a) + translation;
  }
  Sim3d inverse() const {
    const Eigen::Quaterniond q_inv = rotation.conjugate();
    return Sim3d(1.0 / scale, q_inv, -(q_inv * translation) / scale);
  }
  Eigen::Matrix3d R() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = scale * R();
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
};

inline Sim3d operator*(const Sim3d& c_from_b, const Sim3d& b_from_a) {
  return Sim3d(c_from_b.scale * b_from_a.scale, c_from_b.rotation * b_from_a.rotation,
               c_from_b.scale * (c_from_b.rotation * b_from_a.translation) + c_from_b.translation);
}

// A camera pose moved from world frame a to world frame b by the similarity b_from_a: given
// cam_from_a (translation in a's units), returns cam_from_b (translation in b's units), so that
// cam_from_b * (b_from_a * x_in_a) == b_from_a.scale * (cam_from_a * x_in_a). Used both ways:
// map -> CAD (SLAM units to metres) and CAD -> map.
Rigid3d TransformPose(const Rigid3d& cam_from_a, const Sim3d& b_from_a);

// Angle of the rotation between two orientations, in degrees.
double RotationAngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace plumbline
