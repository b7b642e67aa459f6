// Keyframe images for the image panel and the ranked-view strip, decoded off the UI thread.
// OpenCV stays in image_loader.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline::app {

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 4, rows top to bottom
};

struct KeyframeImage {
  RgbaImage rgba;  // for display
  GrayImage gray;  // for window detection and corner snap, as LoadGrayImage reads it
};

// Errors name the file (missing, not an image).
Result<KeyframeImage> LoadKeyframeImage(const std::filesystem::path& path);
// Scaled to max_height pixels high (never enlarged).
Result<RgbaImage> LoadThumbnail(const std::filesystem::path& path, int max_height);

}  // namespace plumbline::app
