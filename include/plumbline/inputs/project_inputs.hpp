// A project from the engineer's own files (issue 12): the CAD model, the folder of photos and the
// map their SLAM/SfM system made, every one checked before anything is written; and relinking a
// project whose inputs moved, checked to be the same model and images.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// What identifies a CAD model for relinking: "<N> elements, names <16 hex digits>" (FNV-1a 64 of
// the sorted element names). Stable across loads of the same file and across formats that keep
// the node names (IFC -> glb).
std::string CadFingerprint(const CadModel& model);

// A map as the engineer points to it: a COLMAP model folder (text or binary), a `plumbline map`
// output folder (map.json: its largest model, the others named in notes), a stella_vslam .msg or a
// native .json.
struct MapInput {
  SlamMap map;
  std::filesystem::path source;    // the file or folder actually read
  std::vector<std::string> notes;  // for the user: which model was taken, what else is there
};
Result<MapInput> ReadMapInput(const std::filesystem::path& path);

struct InputCheckOptions {
  int list_missing = 5;  // missing image names listed in the message (the count is always given)
  // Called per image checked: done, total.
  std::function<void(int, int)> progress;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// Every keyframe's image exists in images_dir and has its camera's size. The error names the
// first missing images and how many, or the first image whose size disagrees.
Status CheckImagesAgainstMap(const SlamMap& map, const std::filesystem::path& images_dir,
                             const InputCheckOptions& options = {});

// The map can be registered: at least two keyframes, each of two observing at least one point.
Status CheckMapUsable(const SlamMap& map, const std::filesystem::path& source);

struct ProjectInputs {
  std::filesystem::path model;       // IFC, glTF/glb, OBJ, ...
  std::filesystem::path images_dir;  // the keyframes' images, named as the map names them
  std::filesystem::path map;         // see ReadMapInput
};

struct NewProjectReport {
  ProjectData
      project;  // unregistered; inputs stored relative to the project file (project_paths.hpp)
  std::size_t cad_elements = 0, cad_triangles = 0;
  int images_checked = 0;
  std::vector<std::string> notes;
};

// Loads and checks every input (the model loads and has elements with triangles; the map reads
// and is usable; every keyframe's image is there with its camera's size) and returns the
// unregistered project that `project_file` will hold. Writes nothing.
Result<NewProjectReport> MakeNewProject(const ProjectInputs& inputs,
                                        const std::filesystem::path& project_file,
                                        const InputCheckOptions& options = {});

// An input of a project that is not where it says.
struct MissingInput {
  std::string input;  // "model" or "images"
  std::string path;   // where it was looked for (resolved against the project file)
  std::string Describe() const { return input + " " + path; }
};
// The inputs of a project that are not where it says; empty when all are there.
std::vector<MissingInput> MissingInputs(const ProjectData& project,
                                        const std::filesystem::path& project_file);

struct RelinkInputs {
  std::filesystem::path model;       // empty = keep
  std::filesystem::path images_dir;  // empty = keep
};

// Points the project at moved inputs after checking they are the same: the model's fingerprint
// (when the project has one; else its element count is all there is to check) and, for images,
// CheckImagesAgainstMap. Changes `project` only when every given input passes. Returns what was
// relinked, for the user.
Result<std::vector<std::string>> RelinkProject(ProjectData& project,
                                               const std::filesystem::path& project_file,
                                               const RelinkInputs& inputs,
                                               const InputCheckOptions& options = {});

}  // namespace plumbline
