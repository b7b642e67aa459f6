// ParseColmapProgress: turns COLMAP 3.8's own progress lines into numbers. The patterns were taken
// from real runs of Debian's colmap 3.8 (feature_extractor, sequential_matcher, exhaustive_matcher,
// mapper); tests/inputs/colmap_mapper_test.cpp holds the captured lines.
#include <regex>

#include "plumbline/inputs/colmap_mapper.hpp"

namespace plumbline {
namespace {

int ToInt(const std::ssub_match& m) { return std::stoi(m.str()); }

}  // namespace

std::optional<ColmapProgress> ParseColmapProgress(const std::string& stage,
                                                  const std::string& line) {
  // feature_extractor, once per image: "Processed file [3/8]".
  static const std::regex processed(R"(^\s*Processed file \[(\d+)/(\d+)\])");
  // sequential_matcher, once per image: "Matching image [3/8] in 0.460s".
  static const std::regex image(R"(^\s*Matching image \[(\d+)/(\d+)\])");
  // exhaustive_matcher, once per block of block_size x block_size images:
  // "Matching block [2/3, 1/3] in 0.000s".
  static const std::regex block(R"(^\s*Matching block \[(\d+)/(\d+), (\d+)/(\d+)\])");
  // mapper, when it starts a model from two images: "Initializing with image pair #4 and #6".
  static const std::regex init(R"(^\s*Initializing with image pair #\d+ and #\d+)");
  // mapper, each try to add an image; the number is the model's image count if it registers:
  // "Registering image #5 (3)".
  static const std::regex reg(R"(^\s*Registering image #\d+ \((\d+)\))");

  std::smatch m;
  try {
    if (std::regex_search(line, m, processed) || std::regex_search(line, m, image))
      return ColmapProgress{stage, ToInt(m[1]), ToInt(m[2]), line};
    if (std::regex_search(line, m, block)) {
      const int row = ToInt(m[1]), rows = ToInt(m[2]), col = ToInt(m[3]), cols = ToInt(m[4]);
      return ColmapProgress{stage, (row - 1) * cols + col, rows * cols, line};
    }
    if (std::regex_search(line, m, init)) return ColmapProgress{stage, 2, 0, line};
    if (std::regex_search(line, m, reg)) return ColmapProgress{stage, ToInt(m[1]), 0, line};
  } catch (const std::out_of_range&) {
    // A number too long for an int is not a progress line we understand.
  }
  return std::nullopt;
}

}  // namespace plumbline
