// The inspection region as planes to texture (paper section 5.6: "the boundaries for each plane in
// the specified region"): the project's fitted planes that coincide with CAD faces of the region,
// each bounded by the rectangle around those faces.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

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
//
// A chart of a CAD face (RegionOptions::cad_face_charts: a column's or slab's side, which no fitted
// plane covers) has plane = -1 and cad_face >= 0; its frame is the face's, the same way round.
struct TexturePlane {
  int plane = -1;     // index into ProjectData::planes; -1 for a CAD face or window-opening chart
  int cad_face = -1;  // CAD face charts: their index among the region's CAD face charts; else -1
  Rigid3d cad_from_plane;
  Eigen::Vector3d outward_normal = Eigen::Vector3d::UnitZ();  // CAD frame, towards the cameras
  double width_m = 0, height_m = 0;
  std::vector<int>
      elements;  // CAD elements with faces on the plane (indices into CadModel::elements)
  double face_area_m2 = 0;  // area of those faces
  // Keyframes (indices into map.keyframes) whose view of the rectangle passed the frustum test,
  // in capture order: the only views texturing looks at.
  std::vector<int> keyframes;

  // Rectangles (plane frame, metres) cut out of the quad: the window openings of a wall, whose
  // reveals and glass are charts of their own (TextureOptions::window_openings).
  std::vector<Eigen::AlignedBox2d> holes;
  // Charts inside a window opening (its glass and four reveals): the opening they are seen through.
  // A view sees such a texel only along a ray that enters the host plane inside `rect` (host
  // plane frame); the CAD is the design and would put the opening elsewhere.
  struct SeenThrough {
    Rigid3d host_cad_from_plane;
    Eigen::AlignedBox2d rect;
  };
  std::optional<SeenThrough> through;
  // Its name in the .glb/.obj: plane_<plane>, face_<cad_face>, window_<n>_glass|left|right|top|
  // bottom; empty = derived from plane and cad_face (ChartName).
  std::string name;

  // Top-left, top-right, bottom-right, bottom-left corners in the CAD frame.
  std::array<Eigen::Vector3d, 4> CornersInCad() const;
  std::string ChartName() const;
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

  // CAD face charts: every planar group of a region element's triangles that lies on no textured
  // plane (column sides, slab tops, bottoms and ends) becomes a chart of its own, outward away from
  // the element's centre and bounded by the rectangle, in face coordinates, of the part some
  // keyframe sees: a grid of cad_face_grid_m cells, each centre inside the group's triangles, on
  // the keyframe's outer side at less than cad_face_max_view_angle_deg, inside its image, not
  // occluded by the CAD model and not behind a textured plane's rectangle (a window reveal or
  // glass behind the wall is hidden by the wall's quad). Groups seen over less than
  // min_face_area_m2, or narrower than cad_face_min_width_m, are left out.
  bool cad_face_charts = true;
  double cad_face_grid_m = 0.05;
  double cad_face_max_view_angle_deg = 80;
  double cad_face_occlusion_margin_m = 0.01;
  double cad_face_min_width_m = 0.05;
  int cad_face_max_grid_cells = 40000;  // coarser grid for bigger faces (a roof slab's top)

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// The planes of the region, largest face area first, then (cad_face_charts) the CAD face charts,
// largest seen area first. Errors (user input): a project without fitted
// planes, a region entry that names no element, a region whose elements lie on no fitted plane,
// and no plane seen by any keyframe.
Result<std::vector<TexturePlane>> FindTexturePlanes(const SpatialDatabase& db,
                                                    const RegionOptions& options = {});

}  // namespace plumbline
