// The as-designed CAD/BIM model as plumbline sees it: one element per meaningful node of the file
// (an IfcWindow, a wall, a slab, ...), each with its own triangles, in metres in the CAD frame.
//
// CAD frame: the model file's own coordinates, converted to metres. assimp delivers IFC with +Y up;
// glTF is +Y up by its specification; the synthetic site is generated +Y up, x east, z south. The
// up axis actually found is recorded in CadModel::up_axis.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plumbline/util/result.hpp"

namespace plumbline {

struct CadElement {
  std::string
      name;  // node name as in the file, e.g. "IfcWindow_M_Fixed:..._1hOSvn6df7F8_7GcBWlR72"
  std::string type;  // "IfcWindow", "IfcWallStandardCase", ...; empty when the name carries no type
  std::string guid;  // IFC GlobalId (22 characters) when the name carries one, else empty
  std::vector<Eigen::Vector3d> vertices;   // unique positions, metres, CAD frame
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
  // Material index (into CadModel::materials) per triangle; empty when the model has none.
  std::vector<int> triangle_material;
  Eigen::AlignedBox3d bbox;  // of vertices; empty box when the element has no geometry
};

struct CadModel {
  std::string source;  // the file it was loaded from, for messages
  std::vector<CadElement> elements;
  std::vector<std::string> materials;  // material names
  Eigen::Vector3d up_axis = Eigen::Vector3d::UnitY();
  std::string up_axis_source = "format default";  // or "file metadata"
  double metres_per_unit = 1.0;                   // scale applied while loading

  std::size_t TriangleCount() const;
  Eigen::AlignedBox3d Bounds() const;
  // An element by exact name, by GlobalId, or nullopt.
  std::optional<std::size_t> FindElement(const std::string& name_or_guid) const;
  // Number of elements per type ("" counted as "untyped").
  std::vector<std::pair<std::string, std::size_t>> CountByType() const;
};

// Splits an IFC-style node name "<IfcType>_<Name>_<GlobalId>" into type and GlobalId
// (shared/FORMATS.md: the GlobalId is the last 22 characters; it may itself contain '_' and '$').
// Returns false when the name is not of that form.
bool ParseIfcNodeName(const std::string& name, std::string* type, std::string* guid);

}  // namespace plumbline
