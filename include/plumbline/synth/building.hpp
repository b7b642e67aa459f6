// The synthetic building in two geometries from one config: as designed (the CAD model handed to
// the engineer) and as built (what the drone films). CAD frame: metres, +Y up, x east, z south.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/inputs/site_config.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// Materials of the rendered scene, by index into CadModel::materials of both models.
enum class SynthMaterial : int { kBrick = 0, kConcrete, kFrame, kGlass, kGround, kCount };
const std::vector<std::string>& SynthMaterialNames();

// One side of the building the drone can fly along.
struct Facade {
  std::string name;        // "south", "east", "north", "west"
  Eigen::Vector3d origin;  // left end seen from outside, at ground level, on the wall face
  Eigen::Vector3d right;   // unit, horizontal, left -> right seen from outside
  Eigen::Vector3d normal;  // unit, horizontal, outward
  double length_m = 0;
  double height_m = 0;
};

struct WindowTruth {
  std::string element;  // same name in both models
  std::string facade;
  // Corners of the window's outer frame on the wall face, CAD frame, ordered top-left, top-right,
  // bottom-right, bottom-left as seen from outside.
  std::array<Eigen::Vector3d, 4> design_corners;
  std::array<Eigen::Vector3d, 4> asbuilt_corners;
  double design_width_m = 0, design_height_m = 0;
  double asbuilt_width_m = 0, asbuilt_height_m = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward
  // Label within the building ("S1-03") and how far it is built (SiteConfig::window_states):
  // "glazed", "frame" (no glass) or "opening" (no frame, no glass; the as-built element is empty).
  std::string label;
  std::string state = "glazed";
};

struct SynthBuilding {
  CadModel design;
  CadModel asbuilt;  // also holds a "Ground" element that the CAD model does not have
  std::vector<WindowTruth> windows;
  std::vector<Facade> facades;
};

// The procedural multi-storey building: walls with openings, slabs, columns and recessed windows,
// each a separate element named "<IfcType>_<label>_<GlobalId>" (GlobalIds derived from the seed).
SynthBuilding BuildProceduralBuilding(const SiteConfig& config, std::mt19937_64& rng);

// An existing CAD model as the as-designed building; the as-built is the same model with every
// IfcWindow widened (config.model_window_widen_ratio) and perturbed (window_deviation_m).
Result<SynthBuilding> BuildFromModel(const SiteConfig& config, std::mt19937_64& rng);

// Helpers shared by both builders.
namespace synth_detail {
// Appends quad a-b-c-d (counter-clockwise seen from the side its normal points to).
void AddQuad(CadElement& e, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d, SynthMaterial m);
// Merges duplicate vertices and computes the bounding box.
void Finish(CadElement& e);
// A flat ground quad of half-size `half_m` at height y, centred on (cx, cz).
CadElement MakeGround(double cx, double cz, double y, double half_m);
// The four sides of an axis-aligned footprint x in [x0, x1], z in [z0, z1], ground at y0.
std::vector<Facade> MakeFacades(double x0, double x1, double z0, double z1, double y0,
                                double height);
// IFC-style 22-character GlobalId derived deterministically from a seed and a label.
std::string MakeGlobalId(std::uint64_t seed, const std::string& label);
}  // namespace synth_detail

}  // namespace plumbline

namespace plumbline {
// Re-indexes a reloaded as-built model's triangle materials onto SynthMaterial by material name
// (an exporter/importer round trip may reorder or add materials). Unknown names become concrete.
void RemapToSynthMaterials(CadModel& model);
}  // namespace plumbline
