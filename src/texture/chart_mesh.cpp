// A chart's triangles (texture.hpp, MeshOf): the rectangle, less its holes. The holes are
// axis-aligned in the plane frame (window openings), so the rectangle is cut into a grid at their
// edges and every cell outside all holes is two triangles; vertices are shared within the grid.
#include <algorithm>
#include <map>

#include "plumbline/texture/texture.hpp"

namespace plumbline {

ChartMesh MeshOf(const TexturedPlane& p) {
  const double w = p.plane.width_m, h = p.plane.height_m;
  std::vector<double> xs = {0, w}, ys = {0, h};
  for (const Eigen::AlignedBox2d& hole : p.plane.holes) {
    xs.push_back(std::clamp(hole.min().x(), 0.0, w));
    xs.push_back(std::clamp(hole.max().x(), 0.0, w));
    ys.push_back(std::clamp(hole.min().y(), 0.0, h));
    ys.push_back(std::clamp(hole.max().y(), 0.0, h));
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());

  ChartMesh mesh;
  std::map<std::pair<size_t, size_t>, int> vertex;
  // uv is affine in the plane coordinates: corners 0 (top-left), 1 (top-right), 3 (bottom-left).
  auto index = [&](size_t i, size_t j) {
    auto [it, fresh] = vertex.try_emplace({i, j}, static_cast<int>(mesh.positions.size()));
    if (fresh) {
      const double x = xs[i], y = ys[j];
      mesh.positions.push_back(p.plane.cad_from_plane * Eigen::Vector3d(x, y, 0));
      const double a = w > 0 ? x / w : 0, b = h > 0 ? y / h : 0;
      mesh.uvs.push_back(p.uv[0] + a * (p.uv[1] - p.uv[0]) + b * (p.uv[3] - p.uv[0]));
    }
    return it->second;
  };
  for (size_t i = 0; i + 1 < xs.size(); ++i)
    for (size_t j = 0; j + 1 < ys.size(); ++j) {
      const double xc = 0.5 * (xs[i] + xs[i + 1]), yc = 0.5 * (ys[j] + ys[j + 1]);
      const bool in_hole = std::any_of(
          p.plane.holes.begin(), p.plane.holes.end(), [&](const Eigen::AlignedBox2d& b) {
            return xc > b.min().x() && xc < b.max().x() && yc > b.min().y() && yc < b.max().y();
          });
      if (in_hole) continue;
      const int tl = index(i, j), tr = index(i + 1, j), br = index(i + 1, j + 1),
                bl = index(i, j + 1);
      mesh.triangles.emplace_back(tl, bl, br);
      mesh.triangles.emplace_back(tl, br, tr);
    }
  return mesh;
}

}  // namespace plumbline
