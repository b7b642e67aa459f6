#include "image_cache.hpp"

#include <opencv2/imgcodecs.hpp>

namespace plumbline::texture_detail {

Result<std::shared_ptr<const cv::Mat>> KeyframeImageCache::Get(int keyframe) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = images_.find(keyframe); it != images_.end()) {
      recent_.splice(recent_.begin(), recent_, it->second.second);
      return it->second.first;
    }
  }
  // Decode outside the lock so that threads decode different keyframes at once.
  const std::filesystem::path path = db_.ImagePath(keyframe);
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) return Error{path.string() + ": missing or not a readable image"};
  const Camera& camera = db_.CameraOf(keyframe);
  if (image.cols != camera.width || image.rows != camera.height)
    return Error{path.string() + ": image is " + std::to_string(image.cols) + "x" +
                 std::to_string(image.rows) + " but its camera is " + std::to_string(camera.width) +
                 "x" + std::to_string(camera.height)};
  auto shared = std::make_shared<const cv::Mat>(std::move(image));
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = images_.find(keyframe); it != images_.end()) return it->second.first;  // raced
  recent_.push_front(keyframe);
  images_[keyframe] = {shared, recent_.begin()};
  bytes_ += static_cast<std::int64_t>(shared->total() * shared->elemSize());
  while (bytes_ > budget_ && recent_.size() > 1) {  // holders keep evicted images alive
    const int oldest = recent_.back();
    recent_.pop_back();
    const auto& m = images_[oldest].first;
    bytes_ -= static_cast<std::int64_t>(m->total() * m->elemSize());
    images_.erase(oldest);
  }
  return shared;
}

}  // namespace plumbline::texture_detail
