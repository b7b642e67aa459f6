#include "mapping.hpp"

#include <csignal>
#include <cstdio>
#include <iostream>

namespace plumbline::cli {
namespace {

// Ctrl+C asks the running step to stop: COLMAP is killed and its work folder removed, instead
// of the whole process dying with a half-made map folder beside the images.
volatile std::sig_atomic_t g_interrupted = 0;
void OnInterrupt(int) { g_interrupted = 1; }

void CatchInterrupt() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool Interrupted() { return g_interrupted != 0; }

// One progress line per change of stage or per tenth of a stage, not one per image of 400.
class ProgressPrinter {
 public:
  void Show(const std::string& stage, int done, int total) {
    const int tenth = total > 0 ? done * 10 / total : done / 25;
    if (stage == stage_ && tenth == tenth_) return;
    stage_ = stage, tenth_ = tenth;
    if (total > 0)
      std::fprintf(stderr, "plumbline: %s %d/%d\n", stage.c_str(), done, total);
    else
      std::fprintf(stderr, "plumbline: %s %d\n", stage.c_str(), done);
  }

 private:
  std::string stage_;
  int tenth_ = -1;
};

bool SetInt(const Args& args, const char* key, long lo, long hi, int* out, std::string* error) {
  const auto v = args.Get(key);
  if (!v) return true;
  long n = 0;
  if (!ParseInt(*v, &n) || n < lo || n > hi) {
    *error = std::string(key) + " must be a whole number in " + std::to_string(lo) + ".." +
             std::to_string(hi);
    return false;
  }
  *out = static_cast<int>(n);
  return true;
}

}  // namespace

std::vector<std::string> MappingFlagKeys() { return {"--fixed-intrinsics"}; }

std::vector<std::string> MappingValueKeys() {
  return {"--video",   "--every",        "--max-frames",    "--matcher",       "--camera-model",
          "--threads", "--max-features", "--camera-params", "--max-image-size"};
}

std::string ParseMappingOptions(const Args& args, ColmapOptions* colmap,
                                VideoFramesOptions* video) {
  std::string error;
  if (auto m = args.Get("--matcher")) colmap->matcher = *m;
  if (auto m = args.Get("--camera-model")) colmap->camera_model = *m;
  if (auto p = args.Get("--camera-params")) colmap->camera_params = *p;
  if (args.Has("--fixed-intrinsics")) colmap->refine_intrinsics = false;
  if (!SetInt(args, "--threads", 0, 256, &colmap->threads, &error) ||
      !SetInt(args, "--max-features", 100, 100000, &colmap->max_num_features, &error) ||
      !SetInt(args, "--max-image-size", 100, 100000, &colmap->max_image_size, &error) ||
      !SetInt(args, "--every", 1, 100000, &video->every, &error) ||
      !SetInt(args, "--max-frames", 2, 100000, &video->max_frames, &error))
    return error;
  if (auto s = colmap->Check(); !s) return s.error().message;
  if (auto s = video->Check(); !s) return s.error().message;
  return {};
}

std::string ExtractFramesWithProgress(const std::filesystem::path& video,
                                      const std::filesystem::path& images_dir,
                                      VideoFramesOptions options) {
  CatchInterrupt();
  ProgressPrinter printer;
  options.progress = [&printer](int done, int total) {
    printer.Show("video frames decoded", done, total);
  };
  options.cancelled = Interrupted;
  const VideoFramesReport r = ExtractVideoFrames(video, images_dir, options);
  if (r.cancelled) return "interrupted: no frames written";
  if (!r.success) return r.message;
  std::fprintf(
      stderr,
      "plumbline: %zu frames written to %s (%d decoded, %d candidates, %d blurred dropped)\n",
      r.images.size(), images_dir.string().c_str(), r.frames_in_video, r.candidates,
      r.dropped_blurred);
  return {};
}

ColmapReport MapWithProgress(const std::filesystem::path& images_dir,
                             const std::filesystem::path& map_dir, ColmapOptions options) {
  CatchInterrupt();
  ProgressPrinter printer;
  options.progress = [&printer](const ColmapProgress& p) {
    static const std::map<std::string, std::string> names = {
        {"extract", "COLMAP: images with features"},
        {"match", "COLMAP: images matched"},
        {"map", "COLMAP: images registered"},
        {"convert", "COLMAP: models converted"}};
    const auto it = names.find(p.stage);
    printer.Show(it == names.end() ? p.stage : it->second, p.done, p.total);
  };
  options.cancelled = Interrupted;
  ColmapReport r = RunColmapMapper(images_dir, map_dir, options);
  if (r.cancelled) r.message = "interrupted: COLMAP stopped, nothing written";
  if (!r.success) return r;
  for (std::size_t m = 0; m < r.models.size(); ++m)
    std::fprintf(stderr, "plumbline: model %zu: %zu images, %zu points (%s)\n", m,
                 r.models[m].images.size(), r.models[m].points,
                 r.models[m].folder.string().c_str());
  if (!r.images_left_out.empty())
    std::fprintf(stderr, "plumbline: %zu of %d images are in no model (first: %s)\n",
                 r.images_left_out.size(), r.images_in_folder, r.images_left_out.front().c_str());
  return r;
}

}  // namespace plumbline::cli
