// Facts read from an IFC file's STEP text that assimp's scene does not keep: the length unit, the
// IfcProject's GlobalId, each product's placement in the IFC world frame and the storey that
// contains it. Used to export BCF in the file's own coordinates (Z up, metres) and to check that
// plumbline's CAD frame (assimp's, Y up) maps back onto them (shared/FORMATS.md, IFC).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct IfcProduct {
  std::string type;  // "IFCWINDOW", as in the file (upper case)
  std::string name;  // the Name attribute, or empty
  // The product's ObjectPlacement composed down to the world (IfcLocalPlacement chain), with the
  // translation in metres: world_from_product.
  Eigen::Isometry3d world_from_product = Eigen::Isometry3d::Identity();
  bool placed = false;  // false when the placement could not be resolved
  std::string storey;   // the containing IfcBuildingStorey's Name, or empty
};

struct IfcTextFacts {
  double metres_per_unit = 1;                  // of the IfcUnitAssignment's length unit
  std::string length_unit;                     // "METRE", "MILLI METRE", "FOOT", ...
  std::string project_guid;                    // the IfcProject's GlobalId
  std::map<std::string, IfcProduct> products;  // by GlobalId
  struct Storey {
    std::string guid, name;
    double elevation_m = 0;
  };
  std::vector<Storey> storeys;  // by elevation, lowest first
};

// Reads `path` (an .ifc in STEP physical file format). Fails with a message naming the file and
// the entity when it is not STEP text or its unit or placements cannot be read.
Result<IfcTextFacts> ReadIfcText(const std::filesystem::path& path);
Result<IfcTextFacts> ParseIfcText(const std::string& text, const std::string& source);

// The rotation from plumbline's CAD frame to the IFC world frame the model file was authored in
// (Z up). assimp delivers IFC with Y up by rotating -90 degrees about X, so (x, y, z)_cad =
// (x, z, -y)_ifc and ifc_from_cad takes (x, y, z) to (x, -z, y); a model whose up axis is already
// +Z maps by the identity; any other up axis by the shortest rotation onto +Z. Lengths stay in
// metres (BCF's unit).
Eigen::Matrix3d IfcFromCad(const CadModel& model);

}  // namespace plumbline
