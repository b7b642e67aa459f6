// Shared by the fuzz harnesses (issue 15): the readers take paths, so each input is written into a
// per-process scratch folder first, and inputs that stand for several files (a COLMAP model, a
// site folder) are split at a marker line. Header-only; harnesses define LLVMFuzzerTestOneInput.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace plumbline::fuzz {

// The line that separates the files of a multi-file input ("a\n--plumbline-fuzz-part--\nb").
inline constexpr std::string_view kPartMarker = "\n--plumbline-fuzz-part--\n";

// An empty folder of this process's own, /tmp/plumbline-fuzz-PID.
inline std::filesystem::path Scratch() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("plumbline-fuzz-" + std::to_string(getpid()));
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir, ec);
  return dir;
}

inline void WriteBytes(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string_view Bytes(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The input split at kPartMarker into exactly n parts (missing ones empty, extra ones joined
// into the last).
inline std::vector<std::string_view> Parts(std::string_view all, int n) {
  std::vector<std::string_view> parts;
  while (static_cast<int>(parts.size()) < n - 1) {
    const std::size_t at = all.find(kPartMarker);
    if (at == std::string_view::npos) break;
    parts.push_back(all.substr(0, at));
    all.remove_prefix(at + kPartMarker.size());
  }
  parts.push_back(all);
  while (static_cast<int>(parts.size()) < n) parts.emplace_back();
  return parts;
}

// Set by the regression runner: each input's outcome is printed (the fuzzer runs quietly).
inline bool verbose = false;

// Prints what a reader made of the input when verbose: "read" or its error message.
template <typename R>
void Note(const R& result) {
  if (!verbose) return;
  if (result.ok())
    std::printf("  read\n");
  else
    std::printf("  refused: %s\n", result.error().message.c_str());
}

}  // namespace plumbline::fuzz
