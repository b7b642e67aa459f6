// A hidden folder beside a result folder, filled by a long job and renamed into place when the
// job succeeds, so that a failed or cancelled job leaves no half-written result (shared/STYLE.md,
// "nothing half-written is left behind"). Private to src/inputs.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "plumbline/util/result.hpp"

namespace plumbline {

class StagingFolder {
 public:
  // out_dir: absolute, without a trailing '/'. The staging folder is on the same file system
  // (same parent), so the final rename is atomic.
  explicit StagingFolder(const std::filesystem::path& out_dir) : out_dir_(out_dir) {
    static std::atomic<int> counter{0};
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) about "." + std::string.
    std::string name = ".";
    name += out_dir.filename().string();
    name += ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    path_ = out_dir.parent_path() / name;
  }
  ~StagingFolder() {
    std::error_code ec;
    if (!committed_) std::filesystem::remove_all(path_, ec);
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

  Status Create() {
    std::error_code ec;
    std::filesystem::create_directories(path_, ec);
    if (ec)
      return Error{path_.parent_path().string() +
                   ": cannot create a folder there: " + ec.message()};
    return Ok{};
  }
  // Renames the staging folder to out_dir; an empty out_dir is replaced (rename(2) allows it).
  Status Commit() {
    std::error_code ec;
    std::filesystem::rename(path_, out_dir_, ec);
    if (ec)
      return Error{out_dir_.string() +
                   ": cannot move the finished result into place: " + ec.message()};
    committed_ = true;
    return Ok{};
  }

 private:
  std::filesystem::path out_dir_, path_;
  bool committed_ = false;
};

// out_dir made absolute and without a trailing separator ("maps/run/" -> /cwd/maps/run).
inline std::filesystem::path NormalOutDir(const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(out_dir, ec).lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

}  // namespace plumbline
