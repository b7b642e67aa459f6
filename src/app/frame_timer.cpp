#include "frame_timer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace plumbline::app {

void FrameTimer::Tick() {
  const Clock::time_point now = Clock::now();
  if (started_ && intervals_ms_.size() < kKept)
    intervals_ms_.push_back(std::chrono::duration<double, std::milli>(now - last_).count());
  started_ = true;
  last_ = now;
}

void FrameTimer::Reset() {
  intervals_ms_.clear();
  started_ = false;
}

FrameStats FrameTimer::Stats() const { return Summarise(intervals_ms_); }

FrameStats FrameTimer::Summarise(std::vector<double> v) {
  FrameStats s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean_ms = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  const std::size_t n = v.size();
  s.median_ms = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  // Nearest-rank percentile.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * n));
  s.p95_ms = v[std::clamp<std::size_t>(rank, 1, n) - 1];
  s.max_ms = v.back();
  return s;
}

}  // namespace plumbline::app
