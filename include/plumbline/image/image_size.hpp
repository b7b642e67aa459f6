// An image file's width and height without decoding its pixels: checking 400 drone photos
// against the map's cameras must not decode 400 x 12 MP.
#pragma once

#include <filesystem>

#include <Eigen/Core>

#include "plumbline/util/result.hpp"

namespace plumbline {

// Width and height in pixels. JPEG (the SOF marker) and PNG (IHDR) are read from their headers;
// other formats are decoded. Errors name the file: missing, empty, not an image, truncated header.
Result<Eigen::Vector2i> ReadImageSize(const std::filesystem::path& path);

}  // namespace plumbline
