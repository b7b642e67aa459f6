// Picks sharp, evenly spread frames from a video so that COLMAP can map them
// (plumbline/inputs/colmap_mapper.hpp).
//
// Sharpness is the variance of the Laplacian of the grayscale frame (Pech-Pacheco et al., "Diatom
// autofocusing in brightfield microscopy", ICPR 2000): motion blur removes the high frequencies
// that the Laplacian responds to. It is compared with the median of the candidates, not a fixed
// threshold, so that it adapts to the scene's texture and the camera's resolution.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline {

struct VideoFramesOptions {
  int every = 10;        // every N-th frame of the video is a candidate (frame 0, N, 2N, ...)
  int max_frames = 300;  // at most this many are written, evenly spread over the sharp ones
  // A candidate is blurred, and dropped, when its variance of the Laplacian is below
  // blur_ratio x the median of all candidates. 0 keeps every candidate; must be in [0, 1].
  double blur_ratio = 0.5;
  // Frames decoded so far and the expected total; the video is decoded twice (measure, then
  // write), so total is twice the frame count the container reports (an estimate for some files).
  std::function<void(int done, int total)> progress;
  std::function<bool()> cancelled;  // polled once per decoded frame

  // Ok, or an Error naming the option that is out of range.
  Status Check() const;
};

struct VideoFramesReport {
  bool success = false;
  std::string message;  // for the user when it failed, naming the file
  bool cancelled = false;
  int frames_in_video = 0;          // frames decoded
  int candidates = 0;               // every-th frames considered
  int dropped_blurred = 0;          // candidates dropped as blurred
  std::vector<std::string> images;  // names written, capture order (= name order)
};

// Writes the picked frames into out_dir as JPEG (quality 95) named frame_000123.jpg after the
// video's frame index, zero-padded (at least 6 digits) so that name order is capture order.
// out_dir must not exist or be empty. Frames are written into a hidden folder beside out_dir that
// is renamed into place at the end: a missing, undecodable or cancelled video writes nothing.
VideoFramesReport ExtractVideoFrames(const std::filesystem::path& video,
                                     const std::filesystem::path& out_dir,
                                     const VideoFramesOptions& options);

}  // namespace plumbline
