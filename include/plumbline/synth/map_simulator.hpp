// Simulates the sparse map a monocular keyframe SLAM system builds from the rendered keyframes:
// corners are detected in each keyframe (Shi-Tomasi, sub-pixel), back-projected with the true
// depth, associated with existing points whose true position projects within a few pixels onto
// the same surface point, or started as new points whose reference keyframe is the current one.
// At the end positions get depth-proportional noise, poses small noise, and everything is
// expressed in keyframe 0's camera frame at an arbitrary scale, as SLAM reports it.
#pragma once

#include <random>
#include <vector>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/inputs/site_config.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/synth/renderer.hpp"

namespace plumbline {

struct SimulatedMap {
  SlamMap map;                                 // map frame (keyframe 0 = identity, map units)
  std::vector<Eigen::Vector3d> points_in_cad;  // true position of map.points[i], CAD frame
  std::vector<double> reference_depth_m;       // depth of the point in its reference keyframe
  Sim3d cad_from_map;                          // the truth the registration must recover
  std::vector<Rigid3d> true_cam_from_cad;      // per keyframe
};

class MapSimulator {
 public:
  MapSimulator(const SiteConfig& config, const RayCaster& scene, const Camera& camera);

  // Adds the next keyframe in capture order with its true pose and its rendered view.
  void AddKeyframe(const std::string& image_name, double timestamp, const Rigid3d& cam_from_cad,
                   const RenderedView& view);
  // Applies the noise and the map frame; call once after the last keyframe.
  SimulatedMap Finish(std::mt19937_64& rng);

  std::size_t PointCount() const { return points_.size(); }

 private:
  struct TruePoint {
    Eigen::Vector3d p_in_cad;
    int element;
    std::int64_t reference_keyframe;
    double reference_depth;
    std::vector<Observation> observations;
    Eigen::Matrix<std::uint8_t, 3, 1> color;
  };
  const SiteConfig& config_;
  const RayCaster& scene_;
  Camera camera_;
  std::vector<Keyframe> keyframes_;
  std::vector<Rigid3d> cam_from_cad_;
  std::vector<TruePoint> points_;
};

}  // namespace plumbline
