// Straightness of window edges in a rendered view (issue 7, item 3), with the edge locator of
// edge_locator.hpp: each as-built window edge (ground_truth.json corners, the frame's outer edge,
// flush with the wall face) is projected through the undistorted evaluation camera and located in
// the as-built render first; the scan lines accepted there (the frame brighter than the wall, one
// clean step, every pixel of the scan on the window or its wall in the as-built labels and
// textured in the model) are then measured in the model's render. Private to src/texture/.
#pragma once

#include <vector>

#include "plumbline/eval/edge_locator.hpp"
#include "plumbline/eval/texture_eval.hpp"

namespace plumbline::eval_detail {

struct EdgePair {
  EdgeFit truth, model;  // model.ok may be false where its edge could not be located
};

// `grey_truth` / `grey_model` are width x height; `scored` marks pixels both may use; `labels` is
// the as-built element per pixel (-1 sky).
std::vector<EdgePair> MeasureWindowEdges(const std::vector<float>& grey_truth,
                                         const std::vector<float>& grey_model,
                                         const std::vector<std::uint8_t>& scored,
                                         const std::vector<std::int32_t>& labels,
                                         const Camera& camera, const Rigid3d& cam_from_cad,
                                         const Site& site, const CadModel& asbuilt,
                                         const TextureEvalOptions& options);

}  // namespace plumbline::eval_detail
