#include "plumbline/image/image_size.hpp"

#include <array>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

unsigned Be16(const unsigned char* p) { return (p[0] << 8) | p[1]; }
unsigned Be32(const unsigned char* p) {
  return (static_cast<unsigned>(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
}

// JPEG: walk the marker segments to the first start-of-frame (SOF0..SOF15 but DHT, JPG, DAC).
Result<Eigen::Vector2i> JpegSize(std::ifstream& in, const fs::path& path) {
  in.seekg(2);
  while (in) {
    unsigned char marker[4];
    if (!in.read(reinterpret_cast<char*>(marker), 2)) break;
    if (marker[0] != 0xFF)
      return Error{path.string() + ": damaged JPEG header (no marker where one must be)"};
    if (marker[1] == 0xFF) {  // fill bytes
      in.seekg(-1, std::ios::cur);
      continue;
    }
    if (marker[1] == 0xD8 || (marker[1] >= 0xD0 && marker[1] <= 0xD7) || marker[1] == 0x01)
      continue;
    if (!in.read(reinterpret_cast<char*>(marker + 2), 2)) break;
    const unsigned length = Be16(marker + 2);
    if (length < 2)
      return Error{path.string() + ": damaged JPEG header (segment length " +
                   std::to_string(length) + ")"};
    const unsigned m = marker[1];
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      unsigned char sof[5];
      if (!in.read(reinterpret_cast<char*>(sof), 5)) break;
      const int height = static_cast<int>(Be16(sof + 1)), width = static_cast<int>(Be16(sof + 3));
      if (width <= 0 || height <= 0)
        return Error{path.string() + ": JPEG header gives no image size"};
      return Eigen::Vector2i(width, height);
    }
    if (m == 0xD9 || m == 0xDA) break;  // end of image or start of scan before any frame header
    in.seekg(length - 2, std::ios::cur);
  }
  return Error{path.string() + ": truncated JPEG (no frame header with the image size)"};
}

}  // namespace

Result<Eigen::Vector2i> ReadImageSize(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path.string() + ": file not found"};
  if (fs::is_directory(path, ec)) return Error{path.string() + ": is a folder, expected an image"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path.string() + ": cannot open"};
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const std::streamsize got = in.gcount();
  if (got == 0) return Error{path.string() + ": empty file, expected an image"};
  if (got >= 2 && head[0] == 0xFF && head[1] == 0xD8) {
    in.clear();
    return JpegSize(in, path);
  }
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (got >= 8 && std::equal(kPng, kPng + 8, head.begin())) {
    if (got < 24 || head[12] != 'I' || head[13] != 'H' || head[14] != 'D' || head[15] != 'R')
      return Error{path.string() + ": truncated PNG (no IHDR header)"};
    const unsigned width = Be32(&head[16]), height = Be32(&head[20]);
    if (width == 0 || height == 0 || width > 1u << 30 || height > 1u << 30)
      return Error{path.string() + ": PNG header gives no usable image size"};
    return Eigen::Vector2i(static_cast<int>(width), static_cast<int>(height));
  }
  // Anything else (TIFF, BMP, ...): decode once.
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) return Error{path.string() + ": not a readable image"};
  return Eigen::Vector2i(image.cols, image.rows);
}

}  // namespace plumbline
