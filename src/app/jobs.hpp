// Work off the UI thread (shared/STYLE.md, "The viewer"): a Job runs one function on its own
// thread and hands the result to the UI thread, which polls it once per frame. Starting a job
// again while it runs retires the old run: its thread finishes in the background and its result
// is dropped, so the UI never waits for stale work (a std::async future would block in its
// destructor). Threads are joined when the Job is destroyed.
#pragma once

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

// How far a job is, written from its thread (a core progress callback) and read by the UI thread
// once per frame; Cancel, from the UI thread, asks the job to stop at its next check (a core
// `cancelled` callback).
class JobProgress {
 public:
  void Cancel() { cancel_ = true; }
  bool cancelled() const { return cancel_; }
  void Set(const std::string& stage, int done, int total) {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = stage;
    done_ = done;
    total_ = total;
  }
  void Get(std::string* stage, int* done, int* total) const {
    std::lock_guard<std::mutex> lock(mutex_);
    *stage = stage_;
    *done = done_;
    *total = total_;
  }

 private:
  mutable std::mutex mutex_;
  std::atomic<bool> cancel_{false};
  std::string stage_ = "starting";
  int done_ = 0, total_ = 0;
};

template <class T>
class Job {
 public:
  Job() = default;
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;
  ~Job() {
    Retire();
    for (std::thread& t : retired_) t.join();
  }

  // Runs fn on a new thread. An exception escaping fn becomes an Error: a job must never take
  // the window down.
  void Start(std::string label, std::function<Result<T>()> fn) {
    Retire();
    label_ = std::move(label);
    started_ = std::chrono::steady_clock::now();
    auto run = std::make_shared<Run>();
    run_ = run;
    thread_ = std::thread([run, fn = std::move(fn)] {
      std::optional<Result<T>> result;
      try {
        result.emplace(fn());
      } catch (const std::exception& e) {
        result.emplace(Error{std::string("internal error: ") + e.what()});
      } catch (...) {
        result.emplace(Error{"internal error (unknown exception)"});
      }
      std::lock_guard<std::mutex> lock(run->mutex);
      run->result = std::move(result);
      run->done = true;
    });
  }

  // Drops the current run, if any: its thread finishes in the background and its result is never
  // polled (e.g. work for a project that is no longer open).
  void Cancel() { Retire(); }

  bool busy() const { return run_ != nullptr; }
  const std::string& label() const { return label_; }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  // The result once, on the first poll after the run finished; nullopt while running or idle.
  std::optional<Result<T>> Poll() {
    if (!run_ || !run_->done) return std::nullopt;
    std::optional<Result<T>> out;
    {
      std::lock_guard<std::mutex> lock(run_->mutex);
      out = std::move(run_->result);
    }
    run_.reset();
    thread_.join();
    JoinFinishedRetired();
    return out;
  }

 private:
  struct Run {
    std::mutex mutex;
    std::atomic<bool> done{false};
    std::optional<Result<T>> result;
  };
  void Retire() {
    if (thread_.joinable()) {
      retired_.push_back(std::move(thread_));
      retired_runs_.push_back(run_);
    }
    run_.reset();
    JoinFinishedRetired();
  }
  void JoinFinishedRetired() {
    for (std::size_t i = 0; i < retired_.size();) {
      if (retired_runs_[i] && !retired_runs_[i]->done) {
        ++i;
        continue;
      }
      retired_[i].join();
      retired_.erase(retired_.begin() + i);
      retired_runs_.erase(retired_runs_.begin() + i);
    }
  }
  std::string label_;
  std::chrono::steady_clock::time_point started_;
  std::shared_ptr<Run> run_;
  std::thread thread_;
  std::vector<std::thread> retired_;
  std::vector<std::shared_ptr<Run>> retired_runs_;
};

}  // namespace plumbline::app
