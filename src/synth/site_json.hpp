// JSON shapes of the site files (internal to the synth module; docs/synthetic-site.md).
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "plumbline/inputs/site.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/synth/flight.hpp"
#include "plumbline/synth/map_simulator.hpp"

namespace plumbline {

nlohmann::json Vec(const Eigen::Vector3d& v);
nlohmann::json Vec(const Eigen::Vector2d& v);
nlohmann::json QuatWxyz(const Eigen::Quaterniond& q);

// ground_truth.json (contract of issue 2, section 5; keys may be added, never renamed).
nlohmann::json GroundTruthJson(const SiteConfig& config, const Camera& camera,
                               const SimulatedMap& sim, const std::vector<FlightPose>& flight,
                               const SynthBuilding& building, const SiteClicks& clicks);
// truth/map_points.json: {"points": [[id, x, y, z, reference_depth_m], ...]} in the CAD frame.
nlohmann::json TrueMapPointsJson(const SimulatedMap& sim);
// site.json: names every file of the site.
nlohmann::json SiteIndexJson(const SiteConfig& config);

}  // namespace plumbline
