#include "image_loader.hpp"

#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace plumbline::app {
namespace {

Result<cv::Mat> ReadColour(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path.string() + ": image not found"};
  cv::Mat bgr;
  try {
    bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Error{path.string() + ": cannot decode the image: " + e.what()};
  }
  if (bgr.empty()) return Error{path.string() + ": not an image OpenCV can read (or truncated)"};
  return bgr;
}

RgbaImage ToRgba(const cv::Mat& bgr) {
  cv::Mat rgba;
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  RgbaImage out;
  out.width = rgba.cols;
  out.height = rgba.rows;
  out.pixels.assign(rgba.datastart, rgba.dataend);
  return out;
}

}  // namespace

Result<KeyframeImage> LoadKeyframeImage(const std::filesystem::path& path) {
  Result<cv::Mat> bgr = ReadColour(path);
  if (!bgr.ok()) return bgr.error();
  Result<GrayImage> gray = LoadGrayImage(path);
  if (!gray.ok()) return gray.error();
  KeyframeImage out;
  out.rgba = ToRgba(*bgr);
  out.gray = std::move(*gray);
  return out;
}

Result<RgbaImage> LoadThumbnail(const std::filesystem::path& path, int max_height) {
  Result<cv::Mat> bgr = ReadColour(path);
  if (!bgr.ok()) return bgr.error();
  if (bgr->rows <= max_height) return ToRgba(*bgr);
  cv::Mat small;
  const double s = static_cast<double>(max_height) / bgr->rows;
  cv::resize(*bgr, small, cv::Size(), s, s, cv::INTER_AREA);
  return ToRgba(small);
}

}  // namespace plumbline::app
