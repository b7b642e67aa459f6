#include "image_cache.hpp"

#include <exception>

#include <opencv2/imgcodecs.hpp>

#include "plumbline/util/files.hpp"

namespace plumbline::texture_detail {
namespace {

// The image file decoded to BGR 8-bit. Errors name the file: missing, empty, a JPEG cut short
// (libjpeg would decode it with a warning and grey rows, as LoadGrayImage also refuses), or not an
// image.
Result<cv::Mat> DecodeColour(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes) return bytes.error();
  const std::string& b = *bytes;
  if (b.empty()) return Error{path.string() + ": empty file, expected an image"};
  if (b.size() >= 2 && static_cast<unsigned char>(b[0]) == 0xFF &&
      static_cast<unsigned char>(b[1]) == 0xD8) {
    size_t end = b.size();
    while (end > 2 && (b[end - 1] == '\0' || b[end - 1] == '\n')) --end;  // tolerated padding
    if (end < 4 || static_cast<unsigned char>(b[end - 2]) != 0xFF ||
        static_cast<unsigned char>(b[end - 1]) != 0xD9)
      return Error{path.string() + ": truncated JPEG (no end-of-image marker)"};
  }
  const cv::Mat raw(1, static_cast<int>(b.size()), CV_8UC1, const_cast<char*>(b.data()));
  cv::Mat image = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (image.empty()) return Error{path.string() + ": not a readable image (corrupt or truncated?)"};
  return image;
}

}  // namespace

Result<std::shared_ptr<const cv::Mat>> KeyframeImageCache::Get(int keyframe) {
  std::promise<Result<std::shared_ptr<const cv::Mat>>> promise;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (auto it = images_.find(keyframe); it != images_.end()) {
      recent_.splice(recent_.begin(), recent_, it->second.second);
      return it->second.first;
    }
    if (auto it = decoding_.find(keyframe); it != decoding_.end()) {
      auto pending = it->second;
      lock.unlock();
      return pending.get();
    }
    decoding_.emplace(keyframe, promise.get_future().share());
  }
  // Decoded outside the lock, so that threads decode different keyframes at once. What the decoder
  // throws is this keyframe's error, for the threads waiting too (the promise must be kept).
  Result<std::shared_ptr<const cv::Mat>> result = Error{"not decoded"};
  try {
    result = Decode(keyframe);
  } catch (const std::exception& e) {
    result = Error{db_.ImagePath(keyframe).string() + ": decoding threw: " + e.what()};
  }
  std::lock_guard<std::mutex> lock(mutex_);
  decoding_.erase(keyframe);
  if (result) Insert(keyframe, *result);
  promise.set_value(result);
  return result;
}

Result<std::shared_ptr<const cv::Mat>> KeyframeImageCache::Decode(int keyframe) const {
  const std::filesystem::path path = db_.ImagePath(keyframe);
  auto decoded = DecodeColour(path);
  if (!decoded) return decoded.error();
  cv::Mat image = std::move(*decoded);
  const Camera& camera = db_.CameraOf(keyframe);
  if (image.cols != camera.width || image.rows != camera.height)
    return Error{path.string() + ": image is " + std::to_string(image.cols) + "x" +
                 std::to_string(image.rows) + " but its camera is " + std::to_string(camera.width) +
                 "x" + std::to_string(camera.height)};
  return std::make_shared<const cv::Mat>(std::move(image));
}

void KeyframeImageCache::Insert(int keyframe, const std::shared_ptr<const cv::Mat>& image) {
  recent_.push_front(keyframe);
  images_[keyframe] = {image, recent_.begin()};
  bytes_ += static_cast<std::int64_t>(image->total() * image->elemSize());
  while (bytes_ > budget_ && recent_.size() > 1) {  // holders keep evicted images alive
    const int oldest = recent_.back();
    recent_.pop_back();
    const auto& m = images_[oldest].first;
    bytes_ -= static_cast<std::int64_t>(m->total() * m->elemSize());
    images_.erase(oldest);
  }
}

}  // namespace plumbline::texture_detail
