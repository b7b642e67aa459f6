// The selected element's outline on a keyframe (paper section 5.4: the engineer checks that the
// view shows the element): the outward face's edges projected through the keyframe's camera with
// its lens distortion, sampled along each edge, because a straight edge images as a curve.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline::app {

// Distorted pixels of a closed polyline through TL, TR, BR, BL, samples_per_side points per edge;
// empty when any sample is behind the camera.
std::vector<Eigen::Vector2d> ProjectFaceOutline(const Camera& camera, const Rigid3d& cam_from_cad,
                                                const ElementFace& face, int samples_per_side = 16);

}  // namespace plumbline::app
