// Frame times of the window: the interval between the starts of consecutive frames, which covers
// input, UI, scene and ImGui rendering and the buffer swap.
#pragma once

#include <chrono>
#include <cstddef>
#include <vector>

namespace plumbline::app {

struct FrameStats {
  std::size_t count = 0;
  double mean_ms = 0, median_ms = 0, p95_ms = 0, max_ms = 0;
};

class FrameTimer {
 public:
  // Call at the start of every frame.
  void Tick();
  // Forget what was measured (a script starts a measured run with reset_frame_times).
  void Reset();
  FrameStats Stats() const;
  // Summary of a list of intervals (exposed for tests).
  static FrameStats Summarise(std::vector<double> intervals_ms);

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kKept = 20000;  // a long script run, not unbounded
  bool started_ = false;
  Clock::time_point last_;
  std::vector<double> intervals_ms_;
};

}  // namespace plumbline::app
