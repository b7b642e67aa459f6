// plumbline map: a map from photos (or a video's frames) with COLMAP as the mapper, for projects
// whose engineer has no SLAM map (issue 12).
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mapping.hpp"

namespace plumbline::cli {

nlohmann::json ColmapReportJson(const ColmapReport& r) {
  nlohmann::json models = nlohmann::json::array();
  for (const ColmapModel& m : r.models)
    models.push_back(
        {{"folder", m.folder.string()}, {"images", m.images.size()}, {"points", m.points}});
  return {{"images_in_folder", r.images_in_folder}, {"models", models},
          {"images_left_out", r.images_left_out},   {"dropped_models", r.dropped_models},
          {"stage_seconds", r.stage_seconds},       {"log", r.log_file.string()}};
}

int RunMap(int argc, char** argv) {
  Args args;
  std::vector<std::string> keys = MappingValueKeys();
  keys.insert(keys.end(), {"--images", "--out"});
  std::vector<std::string> flags = MappingFlagKeys();
  flags.push_back("--help");
  if (auto e = ParseArgs(argc, argv, 2, keys, flags, &args); !e.empty()) return Fail("map", e);
  if (args.Has("--help") || !args.positional.empty() || !args.Get("--images") ||
      !args.Get("--out")) {
    std::cout
        << "usage: plumbline map --images DIR --out MAP_DIR [--video FILE [--every N] "
           "[--max-frames K]]\n"
           "                     [--matcher sequential|exhaustive] [--camera-model "
           "OPENCV|SIMPLE_RADIAL|...]\n"
           "                     [--camera-params P1,P2,... [--fixed-intrinsics]] [--threads N] "
           "[--max-features N]\n"
           "  runs COLMAP (feature_extractor, the matcher, mapper, model_converter) on the images "
           "and\n"
           "  writes MAP_DIR (map.json lists the models, largest first). With --video, its frames\n"
           "  (every N-th, blurred ones dropped, at most K) are first written to DIR.\n";
    return args.Has("--help") ? 0 : 1;
  }
  ColmapOptions colmap;
  VideoFramesOptions video;
  if (auto e = ParseMappingOptions(args, &colmap, &video); !e.empty()) return Fail("map", e);
  const std::filesystem::path images = *args.Get("--images"), out = *args.Get("--out");
  if (auto v = args.Get("--video"))
    if (auto e = ExtractFramesWithProgress(*v, images, video); !e.empty()) return Fail("map", e);
  const ColmapReport r = MapWithProgress(images, out, colmap);
  if (!r.success) return Fail("map", r.message);
  nlohmann::json j = ColmapReportJson(r);
  j["map"] = out.string();
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
