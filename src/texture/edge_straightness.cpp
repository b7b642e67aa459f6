#include "edge_straightness.hpp"

#include <cmath>

namespace plumbline::texture_detail {
namespace {

float Bilinear(const std::vector<float>& img, int w, int h, double x, double y) {
  x = std::clamp(x, 0.0, w - 1.0);
  y = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(x), w - 2), y0 = std::min(static_cast<int>(y), h - 2);
  const double a = x - x0, b = y - y0;
  auto at = [&](int cx, int cy) { return img[static_cast<size_t>(cy) * w + cx]; };
  return static_cast<float>((1 - b) * ((1 - a) * at(x0, y0) + a * at(x0 + 1, y0)) +
                            b * ((1 - a) * at(x0, y0 + 1) + a * at(x0 + 1, y0 + 1)));
}

}  // namespace

std::vector<double> EdgeDeviations(const std::vector<float>& grey, const std::vector<std::uint8_t>& valid,
                                   const Camera& camera, const Rigid3d& cam_from_cad, const Site& site,
                                   const RayCaster& asbuilt_scene, const TextureEvalOptions& options) {
  const int w = camera.width, h = camera.height;
  const Eigen::Vector3d centre = cam_from_cad.Center();
  const double reach = options.edge_search_px;
  auto project = [&](const Eigen::Vector3d& p) -> std::optional<Eigen::Vector2d> { return camera.Project(cam_from_cad * p); };
  auto usable = [&](const Eigen::Vector2d& q) {
    const int x = static_cast<int>(std::lround(q.x())), y = static_cast<int>(std::lround(q.y()));
    if (x < 1 || y < 1 || x >= w - 1 || y >= h - 1) return false;
    return valid.empty() || valid[static_cast<size_t>(y) * w + x] != 0;
  };
  std::vector<double> deviations;
  for (const SiteWindowTruth& window : site.windows) {
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector3d P0 = window.asbuilt_corners[e], P1 = window.asbuilt_corners[(e + 1) % 4];
      const auto q0 = project(P0), q1 = project(P1);
      if (!q0 || !q1 || !camera.IsInside(*q0) || !camera.IsInside(*q1)) continue;
      const double length = (*q1 - *q0).norm();
      if (length < options.min_edge_length_px) continue;
      const Eigen::Vector2d along = (*q1 - *q0) / length, across(-along.y(), along.x());
      std::vector<Eigen::Vector2d> found;  // (position along, offset across)
      for (double s = 0.1 * length; s <= 0.9 * length; s += options.edge_sample_step_px) {
        const Eigen::Vector3d P = P0 + (s / length) * (P1 - P0);  // near enough on a short edge
        const Eigen::Vector3d d = P - centre;
        if (asbuilt_scene.Occluded(centre, d, 0, d.norm() - 0.03)) continue;
        const auto q = project(P);
        if (!q || !usable(*q + (reach + 1) * across) || !usable(*q - (reach + 1) * across)) continue;
        // Strongest step across the line, to a quarter pixel, refined by a parabola.
        constexpr double kStep = 0.25;
        double best = -1, best_o = 0, prev = 0, next = 0;
        std::vector<double> g;
        for (double o = -reach; o <= reach + 1e-9; o += kStep) {
          const Eigen::Vector2d a = *q + (o + 0.5) * across, b = *q + (o - 0.5) * across;
          g.push_back(std::abs(Bilinear(grey, w, h, a.x(), a.y()) - Bilinear(grey, w, h, b.x(), b.y())));
        }
        int bi = 0;
        for (int i = 0; i < static_cast<int>(g.size()); ++i)
          if (g[i] > best) best = g[bi = i];
        if (best < 10) continue;  // no edge here (intensities 0..255)
        best_o = -reach + bi * kStep;
        if (bi > 0 && bi + 1 < static_cast<int>(g.size())) {
          prev = g[bi - 1];
          next = g[bi + 1];
          const double denom = prev - 2 * best + next;
          if (denom < 0) best_o += kStep * 0.5 * (prev - next) / denom;
        }
        found.emplace_back(s, best_o);
      }
      if (found.size() < 6) continue;
      // Least-squares line offset = a + b * s, and the largest residual.
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (const auto& f : found) {
        sx += f.x();
        sy += f.y();
        sxx += f.x() * f.x();
        sxy += f.x() * f.y();
      }
      const double n = static_cast<double>(found.size());
      const double b = (n * sxy - sx * sy) / std::max(1e-12, n * sxx - sx * sx), a = (sy - b * sx) / n;
      double worst = 0;
      for (const auto& f : found) worst = std::max(worst, std::abs(f.y() - (a + b * f.x())) / std::sqrt(1 + b * b));
      deviations.push_back(worst);
    }
  }
  return deviations;
}

}  // namespace plumbline::texture_detail
