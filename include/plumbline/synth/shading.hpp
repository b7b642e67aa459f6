// Procedural surface appearance of the synthetic site: brick, concrete, window frames, glass and
// ground, textured in world space so that corner detectors and NCC find real structure, under the
// flight's sun. Deterministic: the same point always gets the same colour.
#pragma once

#include <Eigen/Core>

#include "plumbline/synth/building.hpp"

namespace plumbline {

// The light of one flight (SiteConfig::sun_direction, exposure); the default is the fixed sun of
// every site made before flights had their own.
struct SceneLight {
  Eigen::Vector3d sun = Eigen::Vector3d(0.45, 0.75, 0.5).normalized();  // towards the sun, unit
  float exposure = 1.0f;                                                // on every colour
  // The procedural textures are functions of the CAD position: two buildings whose walls share a
  // plane would show the same bricks there. Another salt gives another building's surfaces.
  int texture_salt = 0;
};

// Linear RGB in [0, 1] of a surface point seen along `view_dir` (unit, from camera to point).
Eigen::Vector3f ShadeSurface(SynthMaterial material, const Eigen::Vector3d& p_in_cad,
                             const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir,
                             const SceneLight& light = {});

// Colour of the sky in direction `dir` (unit) for rays that hit nothing.
Eigen::Vector3f ShadeSky(const Eigen::Vector3d& dir, const SceneLight& light = {});

}  // namespace plumbline
