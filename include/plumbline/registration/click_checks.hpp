// Checks that refuse a registration its four clicks do not support (issue 15, item 6): clicks
// nearly on one line, a triangulated corner that the alignment leaves far from its CAD corner (a
// click on another window, or on a keyframe that does not show the clicked one), a map that the
// alignment leaves off the model (pixels and CAD corners in different orders). Each returns a
// message naming the click, or empty when the clicks pass. Thresholds: RegistrationOptions;
// their margins over correct registrations: docs/registration.md, "Faulty clicks".
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"

namespace plumbline {

// How far four points are from lying on one line: the largest |cross product| of two sides of a
// triangle of three of them over their extent squared (0: collinear; 0.5: a square).
double QuadSpread(const std::array<Eigen::Vector2d, 4>& p);
double QuadSpread(const std::array<Eigen::Vector3d, 4>& p);

// Refuses clicks (pixels) or CAD points whose spread is below min_spread, naming the two points
// nearest the line through the farthest pair.
std::string CheckClickSpread(const std::array<Eigen::Vector2d, 4>& pixels, double min_spread);
std::string CheckCadSpread(const std::array<Eigen::Vector3d, 4>& cad_points, double min_spread);

// After the alignment: each triangulated corner (map frame) mapped by cad_from_map must lie within
// max_offset_rel of the CAD quadrilateral's size (its longest side or diagonal) of its CAD corner.
// Names the click farthest off.
std::string CheckCornerOffsets(const std::array<Eigen::Vector3d, 4>& triangulated_in_map,
                               const std::array<Eigen::Vector3d, 4>& cad_points,
                               const std::array<Eigen::Vector2d, 4>& pixels,
                               const Sim3d& cad_from_map, double max_offset_rel);

// After the alignment, keyframe 0 (camera centre in the CAD frame) must see the clicked CAD
// corners: more than max_occluded of them hidden behind the model (stopping margin_m short of
// each) means the alignment looks at the window from behind (pixels and CAD corners in mirrored
// orders). Names the first hidden click.
std::string CheckCornersSeen(const std::array<Eigen::Vector3d, 4>& cad_points,
                             const std::array<Eigen::Vector2d, 4>& pixels,
                             const Eigen::Vector3d& camera_centre_in_cad, const RayCaster& scene,
                             int max_occluded, double margin_m);

// The angle (degrees) between keyframe 0's image up (-y of the camera) and the model's up axis.
double ImageUpAngleDeg(const Rigid3d& cam0_from_cad, const Eigen::Vector3d& up_axis_in_cad);
// After the alignment: keyframe 0 not turned further than max_angle_deg from upright. Photos of a
// facade are taken upright; CAD corners rotated a quarter or half a turn against the pixels turn
// it on its side or upside down (on the presets' square windows nothing else tells). Names the
// click whose CAD corner the alignment reprojects farthest from it.
std::string CheckUpright(const Rigid3d& cam0_from_cad, const Eigen::Vector3d& up_axis_in_cad,
                         double max_angle_deg, const std::array<Eigen::Vector3d, 4>& cad_points,
                         const std::array<Eigen::Vector2d, 4>& pixels, const Camera& camera);

// The fraction of map points (every stride-th of them, at most max_points) that cad_from_map puts
// within distance_m of the model's surface. Loose on purpose: a map bent by decimetres (COLMAP on
// few images) stays near the model, an alignment turned or moved by a window's width does not.
double FractionNearModel(const std::vector<Eigen::Vector3d>& points_in_map,
                         const Sim3d& cad_from_map, const RayCaster& scene, double distance_m,
                         int max_points);
// Refuses a fraction below min_fraction, naming the click whose CAD corner the alignment
// reprojects farthest from it in keyframe 0 (cam0_from_cad: the aligned pose).
std::string CheckMapOnModel(double fraction, double min_fraction, double distance_m,
                            const std::array<Eigen::Vector3d, 4>& cad_points,
                            const std::array<Eigen::Vector2d, 4>& pixels, const Camera& camera,
                            const Rigid3d& cam0_from_cad);

// "click 3 (pixel 812, 440)", the form every message names a click in.
std::string ClickName(int index, const Eigen::Vector2d& pixel);

}  // namespace plumbline
