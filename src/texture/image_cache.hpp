// Decoded keyframe images shared by the planes of one texturing run, least recently used first
// out when over budget. Thread-safe. Private to src/texture/ (OpenCV stays in this module).
#pragma once

#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>

#include <opencv2/core.hpp>

#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline::texture_detail {

class KeyframeImageCache {
 public:
  KeyframeImageCache(const SpatialDatabase& db, std::int64_t budget_bytes) : db_(db), budget_(budget_bytes) {}

  // The keyframe's image, BGR 8-bit, at the camera's size. Errors name the file: missing, not an
  // image, or a size other than the camera's.
  Result<std::shared_ptr<const cv::Mat>> Get(int keyframe);

 private:
  const SpatialDatabase& db_;
  std::int64_t budget_;
  std::int64_t bytes_ = 0;
  std::mutex mutex_;
  std::list<int> recent_;  // most recent first
  std::map<int, std::pair<std::shared_ptr<const cv::Mat>, std::list<int>::iterator>> images_;
};

// Bilinear sample of a BGR 8-bit image at a pixel position (pixel centres at integers), clamped
// at the border.
inline cv::Vec3f SampleBilinear(const cv::Mat& image, double u, double v) {
  const int w = image.cols, h = image.rows;
  u = std::min(std::max(u, 0.0), w - 1.0);
  v = std::min(std::max(v, 0.0), h - 1.0);
  const int x0 = std::min(static_cast<int>(u), w - 2 < 0 ? 0 : w - 2);
  const int y0 = std::min(static_cast<int>(v), h - 2 < 0 ? 0 : h - 2);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const float a = static_cast<float>(u - x0), b = static_cast<float>(v - y0);
  const cv::Vec3b* r0 = image.ptr<cv::Vec3b>(y0);
  const cv::Vec3b* r1 = image.ptr<cv::Vec3b>(y1);
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c)
    out[c] = (1 - b) * ((1 - a) * r0[x0][c] + a * r0[x1][c]) + b * ((1 - a) * r1[x0][c] + a * r1[x1][c]);
  return out;
}

}  // namespace plumbline::texture_detail
