// Straightness of window edges in a rendered view (issue 7, item 3): along each as-built window
// edge, the edge is located across its projected line (strongest intensity step within a few
// pixels), a line is fitted to those positions, and the largest deviation is the edge's figure.
// Private to src/texture/.
#pragma once

#include <vector>

#include "plumbline/texture/texture_eval.hpp"

namespace plumbline::texture_detail {

// Per measured edge, the largest deviation (px) from its fitted line. `grey` is the image
// (width x height floats); `valid`, when not empty, marks pixels whose values may be used.
std::vector<double> EdgeDeviations(const std::vector<float>& grey, const std::vector<std::uint8_t>& valid,
                                   const Camera& camera, const Rigid3d& cam_from_cad, const Site& site,
                                   const RayCaster& asbuilt_scene, const TextureEvalOptions& options);

}  // namespace plumbline::texture_detail
