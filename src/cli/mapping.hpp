// What `plumbline map` and `plumbline new --mapper colmap` share: the COLMAP and video options
// parsed from the command line, and running them with progress on stderr.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "args.hpp"
#include "plumbline/inputs/colmap_mapper.hpp"
#include "plumbline/inputs/video_frames.hpp"

namespace plumbline::cli {

// The option names both commands take (values), for ParseArgs.
std::vector<std::string> MappingValueKeys();
std::vector<std::string> MappingFlagKeys();

// Fills the options from --matcher, --camera-model, --threads, --max-features, --every,
// --max-frames; an error message names the bad option, empty on success.
std::string ParseMappingOptions(const Args& args, ColmapOptions* colmap, VideoFramesOptions* video);

// Frames from `video` into `images_dir` (which must not exist or be empty), progress on stderr.
// Empty on success, else the message.
std::string ExtractFramesWithProgress(const std::filesystem::path& video,
                                      const std::filesystem::path& images_dir,
                                      VideoFramesOptions options);

// COLMAP on images_dir into map_dir, progress on stderr, a summary (models, images left out) on
// stderr at the end. The report's message on failure.
ColmapReport MapWithProgress(const std::filesystem::path& images_dir,
                             const std::filesystem::path& map_dir, ColmapOptions options);

}  // namespace plumbline::cli
