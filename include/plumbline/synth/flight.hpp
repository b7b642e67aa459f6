// The drone's keyframe poses: serpentine passes along each flight facade at the configured
// standoffs and heights, camera facing the facade with a slow yaw sway and a slight downward pitch.
#pragma once

#include <vector>

#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/inputs/site_config.hpp"
#include "plumbline/synth/building.hpp"

namespace plumbline {

struct FlightPose {
  Rigid3d cam_from_cad;
  double timestamp = 0;  // seconds, at the configured flight speed
  std::string facade;
};

// Keyframe poses in capture order. Empty when no flight facade exists.
std::vector<FlightPose> PlanFlight(const SiteConfig& config, const std::vector<Facade>& facades);

// cam_from_cad of a camera at `centre` looking along `forward` with the world's +Y up
// (camera x right, y down, z forward).
Rigid3d LookAlong(const Eigen::Vector3d& centre, const Eigen::Vector3d& forward);

}  // namespace plumbline
