// Loading and exporting CAD models through assimp (IFC 2x3, FBX, OBJ, DAE, glTF/GLB, PLY, ...).
// assimp stays inside src/cad/; nothing here exposes it.
#pragma once

#include <filesystem>
#include <string>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// Where LoadCadModel keeps the models it has read (CadLoadOptions::cache_dir): $PLUMBLINE_CACHE_DIR
// if set, else $XDG_CACHE_HOME/plumbline, else $HOME/.cache/plumbline, else none (empty).
std::filesystem::path DefaultCadCacheDir();

struct CadLoadOptions {
  // Multiplies coordinates after loading, when the file's unit is not metres and carries no
  // unit metadata (e.g. an OBJ in millimetres: 0.001). 0 = take the file's metadata or metres.
  double metres_per_unit = 0.0;
  // Drop elements of these IFC types (spaces are volumes, not surfaces a camera sees).
  std::vector<std::string> skip_types = {"IfcSpace", "IfcOpeningElement"};
  // Read the file in a child process, so that a crash or an endless loop inside assimp on a
  // damaged file (fuzzing found both, docs/reliability.md) is an error message and this program
  // lives on. Off only where the reading must happen here (the fuzz harness, for coverage).
  bool isolate = true;
  // With isolate: a read taking longer than this is stopped and refused (seconds).
  double read_timeout_s = 600.0;
  // A folder for models already read: a file read once (its bytes, name extension, these options,
  // this reader and assimp's version the same) is read again from there, without assimp, in a
  // fraction of the time (a 1M-triangle OBJ: docs/spatial.md). Empty: no cache. Only what was
  // read without error is kept; a damaged or foreign cache file is read past, as if absent.
  std::filesystem::path cache_dir = DefaultCadCacheDir();

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// Loads a model; one element per meaningful node (IFC: each typed product node, owning the meshes
// of its descendants; other formats: each node that carries meshes, owning its descendants'
// meshes). Errors name the file and what is wrong (missing, unreadable, unsupported or malformed,
// no geometry).
Result<CadModel> LoadCadModel(const std::filesystem::path& path,
                              const CadLoadOptions& options = {});

// LoadCadModel in this process, whatever options.isolate says (src/cad/cad_isolated_read.cpp
// calls it in the child).
Result<CadModel> LoadCadModelInProcess(const std::filesystem::path& path,
                                       const CadLoadOptions& options = {});

// Writes a model with one node per element (node name = element name), so that LoadCadModel gives
// the same elements back. Format from the extension: .glb (glTF 2 binary), .gltf, .obj, .ply.
Status ExportCadModel(const CadModel& model, const std::filesystem::path& path);

}  // namespace plumbline
