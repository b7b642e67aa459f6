// Charts for the CAD faces of the region that no textured plane covers (RegionOptions::
// cad_face_charts). Private to src/texture/.
#pragma once

#include <set>
#include <utility>
#include <vector>

#include "plumbline/texture/texture_region.hpp"

namespace plumbline::texture_detail {

// A chart's cad_from_plane (TexturePlane's frame): plane x along `right`, y along `down`, z into
// the face (minus `outward`), origin at the rectangle's top-left corner `top_left` (CAD frame). The
// three axes must be orthonormal with right = outward x down.
Rigid3d CadFromPlane(const Eigen::Vector3d& right, const Eigen::Vector3d& down,
                     const Eigen::Vector3d& outward, const Eigen::Vector3d& top_left);

// Keyframes (capture order) on the rectangle's outer side whose image a grid of n_side x n_side
// points of it reaches: a chart's candidate views.
std::vector<int> FrustumKeyframes(const SpatialDatabase& db, const TexturePlane& plane, int n_side);

// The CAD face charts of `elements` (indices into CadModel::elements), leaving out the triangles
// in `covered` ((element, triangle) pairs already on one of `planes`) and every part behind one of
// `planes`' rectangles; largest seen area first, cad_face numbered from 0 in that order.
std::vector<TexturePlane> FindCadFaceCharts(const SpatialDatabase& db, const RegionOptions& options,
                                            const std::vector<int>& elements,
                                            const std::set<std::pair<int, int>>& covered,
                                            const std::vector<TexturePlane>& planes);

}  // namespace plumbline::texture_detail
