// The inspection region as planes to texture (paper section 5.6: "the boundaries for each plane in
// the specified region"): the project's fitted planes that coincide with CAD faces of the region,
// each bounded by the rectangle around those faces.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// One facade plane of the region.
//
// Plane frame ("plane"): x to the right and y downwards as an observer outside sees the facade,
// z into the facade (minus the outward normal), origin at the top-left corner of the textured
// rectangle [0, width_m] x [0, height_m]; p_in_cad = cad_from_plane * (x, y, 0). A texture of this
// plane is an image whose column axis is x and row axis y, like a camera looking at the facade.
struct TexturePlane {
  int plane = -1;  // index into ProjectData::planes
  Rigid3d cad_from_plane;
  Eigen::Vector3d outward_normal = Eigen::Vector3d::UnitZ();  // CAD frame, towards the cameras
  double width_m = 0, height_m = 0;
  std::vector<int> elements;  // CAD elements with faces on the plane (indices into CadModel::elements)
  double face_area_m2 = 0;    // area of those faces
  // Keyframes (indices into map.keyframes) whose view of the rectangle passed the frustum test,
  // in capture order: the only views texturing looks at.
  std::vector<int> keyframes;

  // Top-left, top-right, bottom-right, bottom-left corners in the CAD frame.
  std::array<Eigen::Vector3d, 4> CornersInCad() const;
};

struct RegionOptions {
  // Element names, IFC GlobalIds or name prefixes ("IfcWallStandardCase_S" takes every south wall);
  // empty: every facade plane that some keyframe sees.
  std::vector<std::string> elements;
  // A CAD triangle lies on a fitted plane when its vertices are this close to it and its normal
  // this parallel: the design is within a few centimetres of what was built.
  double max_distance_m = 0.05;
  double max_angle_deg = 5;
  // Planes with less matching CAD face area than this are left out (slivers, edge strips).
  double min_face_area_m2 = 0.05;
  // A keyframe is a candidate view when at least one sample of a grid this fine over the rectangle
  // projects into its image in front of the camera, and the camera is on the plane's outer side.
  int frustum_samples_per_side = 12;
};

// The planes of the region, largest face area first. Errors (user input): a project without fitted
// planes, a region entry that names no element, a region whose elements lie on no fitted plane,
// and no plane seen by any keyframe.
Result<std::vector<TexturePlane>> FindTexturePlanes(const SpatialDatabase& db, const RegionOptions& options = {});

}  // namespace plumbline
