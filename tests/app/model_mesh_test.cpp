// The 3D view's vertex arrays (src/app/model_mesh.hpp): a cube shows its 12 edges and no face
// diagonals; a flat quad its 4 boundary edges; every triangle keeps its element.
#include <gtest/gtest.h>

#include "model_mesh.hpp"

namespace plumbline::app {
namespace {

CadElement Cube(const std::string& name, double x0) {
  CadElement e;
  e.name = name;
  e.type = "IfcColumn";
  for (int i = 0; i < 8; ++i) e.vertices.emplace_back(x0 + (i & 1), (i >> 1) & 1, (i >> 2) & 1);
  // Two triangles per face; the shared diagonal lies inside the face.
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) {
    e.triangles.emplace_back(f[0], f[1], f[2]);
    e.triangles.emplace_back(f[0], f[2], f[3]);
  }
  e.bbox.extend(Eigen::Vector3d(x0, 0, 0));
  e.bbox.extend(Eigen::Vector3d(x0 + 1, 1, 1));
  return e;
}

TEST(ModelMesh, CubeEdgesWithoutDiagonalsAndElementsKept) {
  CadModel cad;
  cad.elements = {Cube("a", 0), Cube("b", 5)};
  const ModelMesh mesh = BuildModelMesh(cad);
  EXPECT_EQ(mesh.triangle_count(), 24u);
  EXPECT_EQ(mesh.positions.size(), 24u * 9);
  EXPECT_EQ(mesh.edge_count(), 24u);  // 12 per cube
  for (std::size_t e = 0; e < mesh.edge_count(); ++e) {
    // An edge of a unit cube has length 1; a face diagonal would be sqrt(2).
    const float* p = &mesh.edge_positions[6 * e];
    const double dx = p[3] - p[0], dy = p[4] - p[1], dz = p[5] - p[2];
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 1.0, 1e-6);
  }
  EXPECT_EQ(mesh.element_ids.front(), 0);
  EXPECT_EQ(mesh.element_ids.back(), 1);
  for (std::size_t v = 0; v < mesh.element_ids.size(); ++v)
    EXPECT_EQ(mesh.element_ids[v], mesh.positions[3 * v] < 3 ? 0 : 1);
  // Flat shading: the three vertices of a triangle share its unit normal.
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(mesh.normals[k], mesh.normals[3 + k]);
}

TEST(ModelMesh, FlatQuadShowsItsBoundaryAndDegenerateTrianglesAreDropped) {
  CadElement quad;
  quad.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {3, 0, 0}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}};  // the last has zero area
  CadModel cad;
  cad.elements = {quad};
  const ModelMesh mesh = BuildModelMesh(cad);
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_EQ(mesh.edge_count(), 4u);  // the quad's outline, not its diagonal
  for (std::size_t e = 0; e < mesh.edge_count(); ++e) {
    const float* p = &mesh.edge_positions[6 * e];
    const double len =
        std::hypot(static_cast<double>(p[3] - p[0]), static_cast<double>(p[4] - p[1]));
    EXPECT_GT(std::abs(len - std::sqrt(5.0)), 1e-4) << "the diagonal inside the flat quad is drawn";
  }
}

}  // namespace
}  // namespace plumbline::app
