// The workstation's texturing run (issue 7 item 4): TextureRegion on a worker thread, its progress
// callback writing into a TextureProgress the UI thread reads once per frame.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "plumbline/texture/texture.hpp"

namespace plumbline::app {

// Written from the texturing thread (TextureOptions::progress), read by the UI thread; Cancel,
// from the UI thread, makes the run stop at its next plane (TextureOptions::cancelled).
class TextureProgress {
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

struct TexturingResult {
  std::shared_ptr<const TexturedModel> model;
  TextureReport report;
  int db_generation = 0;  // the project it was made for; a result for a closed one is dropped
  std::size_t region_size = 0;
};

// Textures `db` with `options` (its progress callback is set here). Errors are TextureRegion's: a
// project without planes, a region naming no element, unreadable images.
Result<TexturingResult> RunTexturing(std::shared_ptr<const SpatialDatabase> db,
                                     TextureOptions options,
                                     std::shared_ptr<TextureProgress> progress, int db_generation);

}  // namespace plumbline::app
