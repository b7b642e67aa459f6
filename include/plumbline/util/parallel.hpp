// A parallel loop over [0, n) on plain std::threads, items handed out one at a time (rows of a
// texel grid, keyframes): uneven items balance themselves. The one parallel loop of the core.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace plumbline {

// "0 threads" means every hardware thread.
inline int ThreadCount(int requested) {
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

// Calls fn(i) for every i in [0, n); the first exception a worker throws is rethrown here.
template <class Fn>
void ParallelFor(int n, int threads, Fn&& fn) {
  const int workers = std::min(ThreadCount(threads), std::max(n, 1));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    for (int i; (i = next.fetch_add(1)) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace plumbline
