#include "plumbline/eval/registration_truth.hpp"

#include <algorithm>
#include <cmath>

#include "plumbline/registration/horn.hpp"

namespace plumbline {

RegistrationErrors CompareWithTruth(const Sim3d& est, const Sim3d& truth, const SlamMap& map,
                                    const std::vector<Rigid3d>& true_cam_from_cad) {
  RegistrationErrors e;
  e.rotation_error_deg = RotationAngleDeg(est.rotation, truth.rotation);
  e.scale_error_rel = std::abs(est.scale / truth.scale - 1.0);
  double sum = 0;
  const size_t n = std::min(map.keyframes.size(), true_cam_from_cad.size());
  for (size_t k = 0; k < n; ++k)
    sum += (est * map.keyframes[k].cam_from_world.Center() - true_cam_from_cad[k].Center()).norm();
  e.center_error_m = n ? sum / n : 0;
  return e;
}

RegistrationErrors CompareKeyframesWithTruth(const Sim3d& est, const SlamMap& map,
                                             const std::vector<Rigid3d>& true_cam_from_cad) {
  RegistrationErrors e;
  const size_t n = std::min(map.keyframes.size(), true_cam_from_cad.size());
  if (n == 0) return e;
  std::vector<Eigen::Vector3d> estimated, truth;
  double angle = 0, centre = 0;
  for (size_t k = 0; k < n; ++k) {
    const Rigid3d cam_from_cad = TransformPose(map.keyframes[k].cam_from_world, est);
    angle += RotationAngleDeg(cam_from_cad.rotation, true_cam_from_cad[k].rotation);
    estimated.push_back(cam_from_cad.Center());
    truth.push_back(true_cam_from_cad[k].Center());
    centre += (estimated.back() - truth.back()).norm();
  }
  e.rotation_error_deg = angle / n;
  e.center_error_m = centre / n;
  if (const auto fit = EstimateSimilarityHorn(estimated, truth))
    e.scale_error_rel = std::abs(fit->scale - 1.0);
  return e;
}

}  // namespace plumbline
