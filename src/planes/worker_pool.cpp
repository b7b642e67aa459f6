#include "worker_pool.hpp"

#include "plumbline/util/parallel.hpp"

namespace plumbline::planes_detail {

WorkerPool::WorkerPool(int threads) {
  threads = ThreadCount(threads);
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::Run(int tasks, const std::function<void(int)>& fn) {
  if (tasks <= 0) return;
  if (workers_.empty() || tasks == 1) {
    for (int i = 0; i < tasks; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    tasks_ = tasks;
    next_ = 0;
    done_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  Drain();
  // Wait for the tasks, not for the workers: one that wakes late finds nothing left and goes
  // back to sleep without holding up the caller (waking a thread can take longer than a task).
  std::unique_lock<std::mutex> lock(mutex_);
  finished_.wait(lock, [this] { return done_ == tasks_; });
  fn_ = nullptr;
}

// Takes tasks one at a time until none are left. Tasks are coarse (thousands of points each),
// so one lock per task costs little.
void WorkerPool::Drain() {
  for (;;) {
    int task;
    const std::function<void(int)>* fn;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (next_ >= tasks_) return;
      task = next_++;
      fn = fn_;
    }
    (*fn)(task);
    std::lock_guard<std::mutex> lock(mutex_);
    if (++done_ == tasks_) finished_.notify_one();
  }
}

void WorkerPool::WorkerLoop() {
  unsigned seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Drain();
  }
}

}  // namespace plumbline::planes_detail
