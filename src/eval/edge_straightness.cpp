#include "edge_straightness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace plumbline::eval_detail {

std::vector<EdgePair> MeasureWindowEdges(const std::vector<float>& grey_truth,
                                         const std::vector<float>& grey_model,
                                         const std::vector<std::uint8_t>& scored,
                                         const std::vector<std::int32_t>& labels,
                                         const Camera& camera, const Rigid3d& cam_from_cad,
                                         const Site& site, const CadModel& asbuilt,
                                         const TextureEvalOptions& options) {
  const int w = camera.width, h = camera.height;
  std::vector<bool> is_wall(asbuilt.elements.size(), false);
  for (size_t e = 0; e < asbuilt.elements.size(); ++e)
    is_wall[e] = asbuilt.elements[e].type.rfind("IfcWall", 0) == 0;
  EdgeLocatorOptions truth_options = options.edge_locator;
  EdgeLocatorOptions model_options = options.edge_locator;
  // A double edge in the model (two views disagreeing) is a defect to measure, not to skip.
  model_options.max_rival = 1e9;
  model_options.max_extra_spread_px = 1e9;  // the model's edge is blurred by its texels
  model_options.min_samples = 2;
  std::vector<std::uint8_t> mask(static_cast<size_t>(w) * h);
  std::vector<EdgePair> out;
  for (const SiteWindowTruth& window : site.windows) {
    const auto element = asbuilt.FindElement(window.element);
    if (!element) continue;
    std::array<std::optional<Eigen::Vector2d>, 4> q;
    bool inside = true;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d p = cam_from_cad * window.asbuilt_corners[c];
      q[c] = p.z() > 0.1 ? camera.Project(p) : std::nullopt;
      inside = inside && q[c] && camera.IsInside(*q[c]);
      if (q[c]) centre += 0.25 * *q[c];
    }
    if (!inside) continue;
    // Windows on a facade seen more obliquely than max_edge_view_angle_deg are not measured: their
    // edges are foreshortened to a few pixels of frame and the wall beside them is in shade.
    const Eigen::Vector3d mid = 0.25 * (window.asbuilt_corners[0] + window.asbuilt_corners[1] +
                                        window.asbuilt_corners[2] + window.asbuilt_corners[3]);
    const Eigen::Vector3d to_camera = (cam_from_cad.Center() - mid).normalized();
    const auto& k = window.asbuilt_corners;  // TL, TR, BR, BL from outside
    const Eigen::Vector3d outward = (k[3] - k[0]).cross(k[1] - k[0]).normalized();
    if (to_camera.dot(outward) < std::cos(options.max_edge_view_angle_deg * std::numbers::pi / 180))
      continue;
    bool any_long = false;
    for (int e = 0; e < 4; ++e)
      any_long |= (*q[(e + 1) % 4] - *q[e]).norm() >= options.min_edge_length_px;
    if (!any_long) continue;
    // The window's frame and its wall, visible in the as-built render and textured in the model.
    for (size_t i = 0; i < mask.size(); ++i) {
      const int label = labels[i];
      mask[i] = scored[i] && label >= 0 && (label == static_cast<int>(*element) || is_wall[label]);
    }
    const GreyImageView truth_image{grey_truth.data(), w, h, mask.data()};
    const GreyImageView model_image{grey_model.data(), w, h, mask.data()};
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector2d a = *q[e], b = *q[(e + 1) % 4];
      if ((b - a).norm() < options.min_edge_length_px) continue;
      const Eigen::Vector2d d = (b - a).normalized(), left(d.y(), -d.x());
      const bool bright_left = (centre - a).dot(left) > 0;  // the frame is inside the outline
      EdgePair pair;
      pair.truth = LocateStepEdge(truth_image, a, b, bright_left, truth_options);
      if (!pair.truth.ok) continue;
      std::vector<int> lines;
      for (const EdgeSample& s : pair.truth.samples) lines.push_back(ScanLineOf(a, b, s));
      std::sort(lines.begin(), lines.end());
      pair.model = LocateStepEdge(model_image, a, b, bright_left, model_options, &lines);
      pair.model.ok = pair.model.ok && pair.model.counts.located * 2 >= pair.truth.counts.located;
      out.push_back(std::move(pair));
    }
  }
  return out;
}

}  // namespace plumbline::eval_detail
