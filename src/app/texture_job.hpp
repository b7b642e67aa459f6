// The workstation's texturing run (issue 7 item 4): TextureRegion on a worker thread, its progress
// callback writing into a TextureProgress the UI thread reads once per frame.
#pragma once

#include <memory>
#include <string>

#include "jobs.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline::app {

// Written from the texturing thread (TextureOptions::progress), read by the UI thread; Cancel,
// from the UI thread, makes the run stop at its next plane (TextureOptions::cancelled).
using TextureProgress = JobProgress;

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
