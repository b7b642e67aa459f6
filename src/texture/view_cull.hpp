// Which views can see any point of a small convex patch of a plane (a tile of texels): a test
// that never says no to a view that sees some point of the patch, so that the label pass and the
// seam feeds score each texel only against the views that may see its tile. Culling changes no
// label: a view culled here would have scored 0 at every texel of the tile.
#pragma once

#include <span>

#include <Eigen/Core>

#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/camera.hpp"

namespace plumbline::texture_detail {

// The ideal normalised coordinates (z = 1) whose distorted pixel can fall inside the image, as a
// box: the image border, grown by -margin_px where the margin is negative, undistorted and padded.
// It holds while the distortion is one-to-one over the guarded field of view, which is the
// premise of ImageProjector's guard.
struct NormalizedBounds {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};
NormalizedBounds NormalizedBoundsOf(const Camera& camera, double margin_px);

// Whether view may see a point of the convex hull of corners (CAD frame) that faces it within
// cos_limit of outward (ViewScore's test: (centre - p) . outward >= cos_limit |centre - p|) and
// projects inside bounds. False only when no such point exists.
bool MaySee(const KeyframeView& view, const NormalizedBounds& bounds,
            std::span<const Eigen::Vector3d> corners, const Eigen::Vector3d& outward,
            double cos_limit);

// An upper bound on ViewScore's f cos^2(theta) / d (focal f, theta the angle between the direction
// to the camera centre and outward, d the distance) over the hull of corners: cos is at most the
// largest (centre - p) . outward over the corners divided by the least distance to their box.
double ScoreBound(const KeyframeView& view, std::span<const Eigen::Vector3d> corners,
                  const Eigen::Vector3d& outward, double focal);

}  // namespace plumbline::texture_detail
