// A registered site's keyframe images copied into a temporary folder, one keyframe's JPEG cut to
// half its bytes (a copy that stopped half-way; libjpeg would decode it with grey rows, plumbline
// refuses it), and a database reading them there; the folder goes with it. For the per-item
// failure tests (issue 15 item 7: inspect, keyframe check, texture).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline::test {

struct DamagedImages {
  std::filesystem::path dir, damaged;
  std::unique_ptr<SpatialDatabase> db;
  ~DamagedImages() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

inline std::unique_ptr<DamagedImages> WithDamagedImage(const SpatialDatabase& db,
                                                       std::size_t damaged) {
  namespace fs = std::filesystem;
  auto out = std::make_unique<DamagedImages>();
  out->dir = fs::temp_directory_path() / ("plumbline-damaged-" + std::to_string(::getpid()));
  fs::remove_all(out->dir);
  fs::create_directories(out->dir);
  ProjectData p = db.project();
  for (std::size_t k = 0; k < p.map.keyframes.size(); ++k)
    fs::copy_file(db.ImagePath(k), out->dir / p.map.keyframes[k].image);
  out->damaged = out->dir / p.map.keyframes[damaged].image;
  fs::resize_file(out->damaged, fs::file_size(out->damaged) / 2);
  p.images_dir = out->dir.string();
  auto opened = SpatialDatabase::FromData(std::move(p), db.cad());
  EXPECT_TRUE(opened.ok()) << opened.error().message;
  out->db = std::move(*opened);
  return out;
}

}  // namespace plumbline::test
