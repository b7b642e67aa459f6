// A fresh folder per test, removed at the end (the inputs tests).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace plumbline::test {

class TempDir {
 public:
  // In `base` (default: the system temp folder); a test of relative paths wants it beside the
  // inputs it links to.
  explicit TempDir(const std::string& prefix = "test",
                   const std::filesystem::path& base = std::filesystem::temp_directory_path()) {
    std::string name = "plumbline-";  // appended piecewise: GCC 12 warns falsely (-Wrestrict)
    name += prefix;
    name += "-" + std::to_string(::getpid()) + "-" + std::to_string(next_++);
    path_ = base / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& rel) const { return path_ / rel; }

 private:
  static inline int next_ = 0;
  std::filesystem::path path_;
};

}  // namespace plumbline::test
