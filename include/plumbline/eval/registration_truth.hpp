// A registration against a synthetic site's ground truth (issues 1, 12): how far the estimated
// cad_from_map, or the keyframe poses it gives, are from the true ones.
#pragma once

#include <vector>

#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/slam/slam_map.hpp"

namespace plumbline {

// Errors of an estimated cad_from_map against the truth, as the issue defines them: absolute
// rotation error (deg), mean camera-centre error over all keyframes (m, CAD frame), relative
// scale error |s/s_true - 1|.
struct RegistrationErrors {
  double rotation_error_deg = 0, center_error_m = 0, scale_error_rel = 0;
};
// The same errors measured on the keyframes alone, for a map whose own frame the truth does not
// know (another SfM/SLAM map of the site's images): rotation = mean angle between each estimated
// and true camera orientation; centre = mean camera-centre error; scale = |s - 1| of the
// similarity that best maps the estimated centres onto the true ones (Horn).
RegistrationErrors CompareKeyframesWithTruth(const Sim3d& estimate, const SlamMap& map,
                                             const std::vector<Rigid3d>& true_cam_from_cad);
RegistrationErrors CompareWithTruth(const Sim3d& estimate, const Sim3d& truth, const SlamMap& map,
                                    const std::vector<Rigid3d>& true_cam_from_cad);

}  // namespace plumbline
