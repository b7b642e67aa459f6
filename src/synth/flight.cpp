#include "plumbline/synth/flight.hpp"

#include <cmath>

namespace plumbline {

Rigid3d LookAlong(const Eigen::Vector3d& centre, const Eigen::Vector3d& forward) {
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d cad_from_cam;
  cad_from_cam << x, y, z;
  const Eigen::Matrix3d R = cad_from_cam.transpose();
  return Rigid3d(Eigen::Quaterniond(R), -R * centre);
}

std::vector<FlightPose> PlanFlight(const SiteConfig& c, const std::vector<Facade>& facades) {
  std::vector<FlightPose> poses;
  const double speed_mps = 1.5;  // a slow inspection flight; sets the timestamps
  double time = 0;
  int pass_index = 0;
  for (const std::string& name : c.flight_facades) {
    const Facade* f = nullptr;
    for (const Facade& candidate : facades)
      if (candidate.name == name) f = &candidate;
    if (!f) continue;
    for (size_t p = 0; p < c.pass_standoff_m.size(); ++p, ++pass_index) {
      const double standoff = c.pass_standoff_m[p];
      const double height = f->origin.y() + c.pass_height_m[p];
      const double s_begin = -c.flight_margin_m, s_end = f->length_m + c.flight_margin_m;
      const int steps =
          std::max(1, static_cast<int>(std::floor((s_end - s_begin) / c.keyframe_spacing_m)));
      const bool reverse = pass_index % 2 == 1;  // serpentine: every other pass flies back
      for (int k = 0; k <= steps; ++k) {
        const double frac = static_cast<double>(reverse ? steps - k : k) / steps;
        const double s = s_begin + frac * (s_end - s_begin);
        const Eigen::Vector3d centre = Eigen::Vector3d(f->origin.x(), height, f->origin.z()) +
                                       s * f->right + standoff * f->normal;
        // Sway left/right over ~8 keyframes; phase per pass so passes differ.
        const double yaw = c.yaw_sway_deg * M_PI / 180 * std::sin(0.8 * k + 1.3 * pass_index);
        const double pitch = c.pitch_deg * M_PI / 180;
        const Eigen::Vector3d ahead = -f->normal;
        const Eigen::Vector3d forward =
            (std::cos(yaw) * ahead + std::sin(yaw) * f->right) * std::cos(pitch) +
            std::sin(pitch) * Eigen::Vector3d::UnitY();
        if (!poses.empty())
          time += (centre - poses.back().cam_from_cad.Center()).norm() / speed_mps;
        poses.push_back({LookAlong(centre, forward), time, name});
      }
    }
  }
  return poses;
}

}  // namespace plumbline
