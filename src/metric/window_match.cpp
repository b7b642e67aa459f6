// A detected window matched to a CAD window's reprojected outline (window_detector.hpp): the
// rule inspect, the keyframe check and re-localisation share.
#include <cmath>
#include <limits>

#include "plumbline/metric/window_detector.hpp"

namespace plumbline {

namespace {

using Quad = std::array<Eigen::Vector2d, 4>;
Eigen::Vector2d QuadCentre(const Quad& q) { return 0.25 * (q[0] + q[1] + q[2] + q[3]); }
double QuadArea(const Quad& q) {
  double a = 0;
  for (int i = 0; i < 4; ++i) a += q[i].x() * q[(i + 1) % 4].y() - q[(i + 1) % 4].x() * q[i].y();
  return 0.5 * std::abs(a);
}
// Distance of the centres when the detection matches the outline, else infinity.
double MatchDistance(const Quad& detected, const Quad& outline, double centre_fraction,
                     double area_ratio) {
  const double diag = std::max((outline[0] - outline[2]).norm(), (outline[1] - outline[3]).norm());
  const double dist = (QuadCentre(detected) - QuadCentre(outline)).norm();
  const double ratio = QuadArea(detected) / std::max(QuadArea(outline), 1e-9);
  return dist < centre_fraction * diag && ratio < area_ratio && ratio > 1 / area_ratio
             ? dist
             : std::numeric_limits<double>::infinity();
}

}  // namespace

bool OutlineMatches(const Quad& detected, const Quad& outline, double centre_fraction,
                    double area_ratio) {
  return std::isfinite(MatchDistance(detected, outline, centre_fraction, area_ratio));
}

const DetectedWindow* MatchOutline(const std::vector<DetectedWindow>& detections,
                                   const Quad& outline, double centre_fraction, double area_ratio) {
  const DetectedWindow* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const DetectedWindow& d : detections) {
    const double dist = MatchDistance(d.corners, outline, centre_fraction, area_ratio);
    if (dist < best_d) best_d = dist, best = &d;
  }
  return best;
}

}  // namespace plumbline
