// Makes a map from a folder of photos by running COLMAP 3.8's command-line tools
// (shared/BUILD-NOTES.md "COLMAP 3.8"): feature_extractor, sequential_matcher or
// exhaustive_matcher, mapper, then model_converter to text. COLMAP runs on the CPU, headless
// (QT_QPA_PLATFORM=offscreen).
//
// The models come out in COLMAP's frames: poses are cam_from_world of an arbitrary world frame and
// scale, one per model (shared/FORMATS.md, "COLMAP sparse model").
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline {

// One step of progress. stage is "extract", "match", "map" or "convert". For "map", done is the
// number of images in the model being built (it restarts when COLMAP starts another model) and
// total the number of images; for "convert", done counts converted models.
struct ColmapProgress {
  std::string stage;
  int done = 0;
  int total = 0;     // 0 when not known
  std::string line;  // the COLMAP output line it came from (empty for "convert")
};

struct ColmapOptions {
  std::string program = "colmap";      // looked up on PATH unless it contains a '/'
  std::string matcher = "sequential";  // "sequential" (video, walk-through) or "exhaustive"
  // A COLMAP model name (SIMPLE_PINHOLE, ..., FULL_OPENCV). RADIAL (one focal length, k1, k2)
  // by default: OPENCV's separate fx and fy are poorly fixed by a flight along one facade (the tiny
  // preset self-calibrated to fx 512 / fy 386 for 500 / 500; RADIAL to f 504.6).
  std::string camera_model = "RADIAL";
  // Known intrinsics (a calibrated camera, as the paper's flights had), comma-separated in COLMAP's
  // order and convention for camera_model (its pixel centres at +0.5); empty = self-calibrate.
  std::string camera_params;
  bool refine_intrinsics = true;  // false: keep camera_params fixed in COLMAP's bundle adjustment
  bool single_camera = true;      // one camera for all images (one phone, fixed zoom)
  int threads = 0;                // 0 = all cores (COLMAP's -1)
  int max_num_features = 4096;    // per image; matching cost grows with its square
  int max_image_size = 0;         // longest side COLMAP resizes to; 0 = COLMAP's default
  int min_model_images = 3;       // models with fewer registered images are dropped
  // Both are called on the thread that runs RunColmapMapper (keep that thread off the UI).
  std::function<void(const ColmapProgress&)> progress;
  std::function<bool()> cancelled;  // polled about every 100 ms while COLMAP runs

  // Ok, or an Error naming the option that is out of range.
  Status Check() const;
};

// One kept model. folder holds cameras.txt/images.txt/points3D.txt.
struct ColmapModel {
  std::filesystem::path folder;     // out_dir/models/<k>, k as in out_dir/sparse/<k>
  std::vector<std::string> images;  // registered image names, sorted
  std::size_t points = 0;           // 3D points in the model
};

struct ColmapReport {
  bool success = false;
  std::string message;  // for the user when it failed; names the step, program or folder
  bool cancelled = false;
  int images_in_folder = 0;
  std::vector<ColmapModel> models;              // kept models, most images first
  std::vector<std::string> images_left_out;     // in the folder, in no kept model (sorted)
  std::vector<std::string> dropped_models;      // e.g. "sparse/2: 2 images (fewer than 3)"
  std::map<std::string, double> stage_seconds;  // per stage name, wall-clock
  // The whole COLMAP output: out_dir/colmap.log on success; after a failure the run's folder is
  // removed and the log is kept in the system temp folder so that the user can read it; empty
  // after a cancel.
  std::filesystem::path log_file;
};

// Runs COLMAP on every image directly in images_dir (jpg/jpeg/png/tif/tiff, case-insensitive;
// sub-folders are not searched) and writes into out_dir:
//   database.db, sparse/<k>/ (COLMAP binary, as mapper writes them), models/<k>/ (TXT, kept
//   models only), colmap.log, and map.json, an index:
//   {"format":"plumbline-colmap-maps","models":[{"folder":"models/0","images":[...],"points":N}],
//    "images_left_out":[...],"dropped_models":[...]}.
// Work happens in a hidden folder beside out_dir that is renamed into place at the end, so a failed
// or cancelled run leaves no out_dir. Refuses when out_dir exists (the caller decides about
// overwriting). COLMAP runs with out_dir as its working folder and relative paths, so the
// project.ini files it writes stay valid after the rename.
ColmapReport RunColmapMapper(const std::filesystem::path& images_dir,
                             const std::filesystem::path& out_dir, const ColmapOptions& options);

// Parses one line of COLMAP 3.8 output into progress, stage given by the caller's current step;
// nullopt if the line is not progress. Recognised (copied from real runs):
//   "Processed file [3/8]"                      extract: done 3, total 8
//   "Matching image [3/8] in 0.460s"             match (sequential): done 3, total 8
//   "Matching block [2/3, 1/3] in 0.000s"        match (exhaustive): done 4, total 9
//   "Initializing with image pair #4 and #6"     map: done 2 (total 0: the line does not say)
//   "Registering image #5 (3)"                   map: done 3, the image count of the model if it
//                                                registers (total 0)
std::optional<ColmapProgress> ParseColmapProgress(const std::string& stage,
                                                  const std::string& line);

}  // namespace plumbline
