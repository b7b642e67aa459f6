// Decoded keyframe images shared by the planes of one texturing run, least recently used first
// out when over budget. Thread-safe: a keyframe is decoded by the first thread that asks for it,
// and a thread asking meanwhile waits for that decode (the alignment's two threads often want the
// same image at once: on the paper site 87 of 96 keyframes were decoded twice before).
// Private to src/texture/ (OpenCV stays in this module).
#pragma once

#include <cstdint>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>

#include <opencv2/core.hpp>

#include "plumbline/image/bilinear.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline::texture_detail {

class KeyframeImageCache {
 public:
  KeyframeImageCache(const SpatialDatabase& db, std::int64_t budget_bytes)
      : db_(db), budget_(budget_bytes) {}

  // The keyframe's image, BGR 8-bit, at the camera's size. Errors name the file: missing, not an
  // image, or a size other than the camera's.
  Result<std::shared_ptr<const cv::Mat>> Get(int keyframe);

 private:
  // The keyframe's image decoded and checked against its camera.
  Result<std::shared_ptr<const cv::Mat>> Decode(int keyframe) const;
  // Under the lock: a decoded image in, the least recently used out while over budget.
  void Insert(int keyframe, const std::shared_ptr<const cv::Mat>& image);

  const SpatialDatabase& db_;
  std::int64_t budget_;
  std::int64_t bytes_ = 0;
  std::mutex mutex_;
  std::list<int> recent_;  // most recent first
  std::map<int, std::pair<std::shared_ptr<const cv::Mat>, std::list<int>::iterator>> images_;
  // Keyframes being decoded, for the threads that ask for them meanwhile.
  std::map<int, std::shared_future<Result<std::shared_ptr<const cv::Mat>>>> decoding_;
};

// Bilinear sample of a BGR 8-bit image at a pixel position (pixel centres at integers), clamped
// at the border.
inline cv::Vec3f SampleBilinear(const cv::Mat& image, double u, double v) {
  const BilinearTaps<float> t = ClampedBilinearTaps<float>(u, v, image.cols, image.rows);
  const cv::Vec3b* r0 = image.ptr<cv::Vec3b>(t.y0);
  const cv::Vec3b* r1 = image.ptr<cv::Vec3b>(t.y1);
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) out[c] = t.Mix(r0[t.x0][c], r0[t.x1][c], r1[t.x0][c], r1[t.x1][c]);
  return out;
}

}  // namespace plumbline::texture_detail
