#include "plumbline/registration/triangulation.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace plumbline {

Triangulated TriangulateTwoView(const Camera& camera, const Rigid3d& cam0_from_world,
                                const Eigen::Vector2d& pixel0, const Rigid3d& cam1_from_world,
                                const Eigen::Vector2d& pixel1,
                                const TriangulationOptions& options) {
  return TriangulateTwoView(camera, cam0_from_world, pixel0, camera, cam1_from_world, pixel1,
                            options);
}

Triangulated TriangulateTwoView(const Camera& camera0, const Rigid3d& cam0_from_world,
                                const Eigen::Vector2d& pixel0, const Camera& camera1,
                                const Rigid3d& cam1_from_world, const Eigen::Vector2d& pixel1,
                                const TriangulationOptions& options) {
  Triangulated t;
  if (Status s = options.Check(); !s) {
    t.message = s.error().message;
    return t;
  }
  const Eigen::Vector2d x0 = camera0.NormalizedFromPixel(pixel0),
                        x1 = camera1.NormalizedFromPixel(pixel1);
  const Eigen::Matrix<double, 3, 4> P0 = cam0_from_world.matrix(), P1 = cam1_from_world.matrix();
  // Hartley & Zisserman 12.2: x P.row(2) - P.row(0) = 0 and y P.row(2) - P.row(1) = 0 per view.
  Eigen::Matrix4d A;
  A.row(0) = x0.x() * P0.row(2) - P0.row(0);
  A.row(1) = x0.y() * P0.row(2) - P0.row(1);
  A.row(2) = x1.x() * P1.row(2) - P1.row(0);
  A.row(3) = x1.y() * P1.row(2) - P1.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X[3]) < 1e-15) {
    t.message = "the two rays are parallel (the point is at infinity)";
    return t;
  }
  t.point_in_world = X.head<3>() / X[3];
  const Eigen::Vector3d p0 = cam0_from_world * t.point_in_world,
                        p1 = cam1_from_world * t.point_in_world;
  const Eigen::Vector3d ray0 = t.point_in_world - cam0_from_world.Center();
  const Eigen::Vector3d ray1 = t.point_in_world - cam1_from_world.Center();
  t.parallax_deg =
      std::acos(std::clamp(ray0.normalized().dot(ray1.normalized()), -1.0, 1.0)) * 180 / M_PI;
  if (p0.z() <= 0 || p1.z() <= 0) {
    t.message = "the triangulated point lies behind a camera (wrong match?)";
    return t;
  }
  const auto r0 = camera0.Project(p0), r1 = camera1.Project(p1);
  t.reprojection_error_px = Eigen::Vector2d((*r0 - pixel0).norm(), (*r1 - pixel1).norm());
  if (t.parallax_deg < options.min_parallax_deg) {
    t.message = "too little parallax between the two keyframes (" +
                std::to_string(t.parallax_deg).substr(0, 4) + " deg < " +
                std::to_string(options.min_parallax_deg).substr(0, 4) + " deg) to fix the depth";
    return t;
  }
  t.ok = true;
  return t;
}

}  // namespace plumbline
