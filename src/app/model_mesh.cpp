#include "model_mesh.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace plumbline::app {

std::array<float, 3> ElementTypeColor(const std::string& type) {
  if (type == "IfcWindow") return {0.55f, 0.70f, 0.86f};
  if (type == "IfcDoor") return {0.62f, 0.47f, 0.33f};
  if (type == "IfcSlab" || type == "IfcRoof") return {0.72f, 0.70f, 0.66f};
  if (type == "IfcColumn" || type == "IfcBeam") return {0.78f, 0.76f, 0.72f};
  if (type.rfind("IfcWall", 0) == 0) return {0.86f, 0.84f, 0.80f};
  return {0.75f, 0.75f, 0.75f};
}

namespace {

void Push(std::vector<float>& v, const Eigen::Vector3d& p) {
  v.push_back(static_cast<float>(p.x()));
  v.push_back(static_cast<float>(p.y()));
  v.push_back(static_cast<float>(p.z()));
}

std::uint64_t EdgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Boundary and feature edges of one element. Vertices are unique positions per element
// (CadElement), so triangles that share an edge share its two indices.
void AddElementEdges(const CadElement& e, const std::vector<Eigen::Vector3d>& normals,
                     double cos_feature, std::vector<float>& out) {
  struct EdgeUse {
    int a, b;
    int first_triangle;
    int uses = 0;
    bool feature = false;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(e.triangles.size() * 2);
  for (std::size_t t = 0; t < e.triangles.size(); ++t) {
    // A degenerate triangle (zero normal, not drawn) has no edges to show either.
    if (normals[t].squaredNorm() == 0) continue;
    const Eigen::Vector3i& tri = e.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      auto [it, inserted] = edges.try_emplace(EdgeKey(a, b), EdgeUse{a, b, static_cast<int>(t)});
      EdgeUse& use = it->second;
      if (!inserted && normals[t].dot(normals[use.first_triangle]) < cos_feature)
        use.feature = true;
      ++use.uses;
    }
  }
  for (const auto& [key, use] : edges) {
    // One use: the element's open boundary; more than two: a non-manifold seam, worth seeing.
    if (use.uses == 2 && !use.feature) continue;
    Push(out, e.vertices[use.a]);
    Push(out, e.vertices[use.b]);
  }
}

}  // namespace

ModelMesh BuildModelMesh(const CadModel& cad, double feature_angle_deg) {
  ModelMesh mesh;
  const std::size_t n = cad.TriangleCount();
  mesh.positions.reserve(9 * n);
  mesh.normals.reserve(9 * n);
  mesh.colors.reserve(9 * n);
  mesh.element_ids.reserve(3 * n);
  const double cos_feature = std::cos(feature_angle_deg * M_PI / 180.0);
  std::vector<Eigen::Vector3d> normals;
  for (std::size_t ei = 0; ei < cad.elements.size(); ++ei) {
    const CadElement& e = cad.elements[ei];
    const std::array<float, 3> color = ElementTypeColor(e.type);
    normals.assign(e.triangles.size(), Eigen::Vector3d::Zero());
    for (std::size_t t = 0; t < e.triangles.size(); ++t) {
      const Eigen::Vector3i& tri = e.triangles[t];
      const Eigen::Vector3d& a = e.vertices[tri[0]];
      const Eigen::Vector3d& b = e.vertices[tri[1]];
      const Eigen::Vector3d& c = e.vertices[tri[2]];
      const Eigen::Vector3d cross = (b - a).cross(c - a);
      const double area2 = cross.norm();
      if (area2 <= 1e-12) continue;  // degenerate: nothing to draw, no normal to compare
      normals[t] = cross / area2;
      for (int k = 0; k < 3; ++k) {
        Push(mesh.positions, e.vertices[tri[k]]);
        Push(mesh.normals, normals[t]);
        mesh.colors.insert(mesh.colors.end(), color.begin(), color.end());
        mesh.element_ids.push_back(static_cast<int>(ei));
      }
    }
    AddElementEdges(e, normals, cos_feature, mesh.edge_positions);
  }
  return mesh;
}

}  // namespace plumbline::app
