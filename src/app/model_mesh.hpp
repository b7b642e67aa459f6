// The CAD model as vertex arrays for the 3D view, built on the CPU (off the UI thread while a
// project opens): flat-shaded triangles tagged with their element, and the element edges worth
// drawing — an element's boundary edges and its feature edges, where the two triangles' normals
// differ by more than a threshold — so that a window reads as a frame, not as a triangle soup.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "plumbline/cad/cad_model.hpp"

namespace plumbline::app {

// Drawn unlit on the selected element, so that a screenshot can find it (tests/app).
inline constexpr std::array<unsigned char, 3> kHighlightRgb = {255, 128, 0};

struct ModelMesh {
  // Three vertices per triangle, CAD frame, metres; index-aligned arrays.
  std::vector<float> positions;  // x y z
  std::vector<float> normals;    // x y z, the triangle's
  std::vector<float> colors;     // r g b in [0, 1], by element type
  std::vector<int> element_ids;  // index into CadModel::elements
  // Two vertices per edge.
  std::vector<float> edge_positions;
  std::size_t triangle_count() const { return element_ids.size() / 3; }
  std::size_t edge_count() const { return edge_positions.size() / 6; }
};

// feature_angle_deg: edges between triangles whose normals differ by more are drawn.
ModelMesh BuildModelMesh(const CadModel& cad, double feature_angle_deg = 20.0);

// The colour the view gives an element of this IFC type, r g b in [0, 1].
std::array<float, 3> ElementTypeColor(const std::string& type);

}  // namespace plumbline::app
