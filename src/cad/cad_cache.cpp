// LoadCadModel with its cache (CadLoadOptions::cache_dir). Reading a 1M-triangle OBJ through
// assimp in the child takes ~2 s; decoding the same model from its cache file takes a tenth of
// that. A cache file is named by a hash of everything the model read depends on: the file's
// bytes, its name's extension (assimp picks the reader by it), the options, this reader's source
// (PLUMBLINE_CAD_READER_HASH, from CMake) and assimp's version. Files are written whole to a
// temporary name and renamed, so that a reader never sees half of one; the folder keeps the 16
// most recently used, up to 2 GiB.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <assimp/version.h>

#include "cad_encoding.hpp"
#include "plumbline/cad/cad_io.hpp"

#ifndef PLUMBLINE_CAD_READER_HASH
#error "PLUMBLINE_CAD_READER_HASH must name the model reader's source (src/cad/CMakeLists.txt)"
#endif

namespace plumbline {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'P', 'L', 'C', 'A', 'D', 'C', '0', '1'};
constexpr std::size_t kHeader = sizeof kMagic + 2 * sizeof(std::uint64_t);
constexpr std::size_t kMaxEntries = 16;
constexpr std::uintmax_t kMaxBytes = std::uintmax_t{2} << 30;

// splitmix64's finaliser (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
// OOPSLA 2014): a bijective 64-bit mix.
std::uint64_t Mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// A 64-bit hash of bytes: four independent lanes of eight-byte words (so that the multiplies of
// one lane overlap another's), folded with the length. Not cryptographic: it names cache files
// and checks them for damage, where a collision would need a crafted file in the user's own cache.
std::uint64_t Hash(std::string_view bytes, std::uint64_t seed) {
  std::array<std::uint64_t, 4> lane = {Mix(seed), Mix(seed + 1), Mix(seed + 2), Mix(seed + 3)};
  const char* p = bytes.data();
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int l = 0; l < 4; ++l) {
      std::uint64_t w;
      std::memcpy(&w, p + i + 8 * l, 8);
      lane[l] = Mix(lane[l] ^ w);
    }
  std::uint64_t tail = 0;
  std::memcpy(&tail, p + i, n - i > 8 ? 8 : n - i);
  std::uint64_t h = Mix(seed ^ n);
  for (int l = 0; l < 4; ++l) h = Mix(h ^ lane[l]);
  for (; i < n; i += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, p + i, std::min<std::size_t>(8, n - i));
    h = Mix(h ^ w);
  }
  return Mix(h ^ tail);
}

std::optional<std::string> ReadWhole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return std::nullopt;
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) return std::nullopt;
  return bytes;
}

// What the read depends on besides the file's bytes.
std::string Context(const fs::path& path, const CadLoadOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "ext=%s;unit=%a;assimp=%u.%u.%u;reader=%s;skip=", ext.c_str(),
                options.metres_per_unit, aiGetVersionMajor(), aiGetVersionMinor(),
                aiGetVersionRevision(), PLUMBLINE_CAD_READER_HASH);
  std::string context = buffer;
  for (const std::string& type : options.skip_types) context += type + ",";
  return context;
}

std::string Hex(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

std::optional<CadModel> ReadEntry(const fs::path& entry, const std::string& source) {
  const std::optional<std::string> bytes = ReadWhole(entry);
  if (!bytes || bytes->size() < kHeader || std::memcmp(bytes->data(), kMagic, sizeof kMagic) != 0)
    return std::nullopt;
  std::uint64_t size = 0, check = 0;
  std::memcpy(&size, bytes->data() + sizeof kMagic, 8);
  std::memcpy(&check, bytes->data() + sizeof kMagic + 8, 8);
  const std::string_view payload = std::string_view(*bytes).substr(kHeader);
  if (payload.size() != size || Hash(payload, 0x706c636164ull) != check) return std::nullopt;
  Result<CadModel> model = DecodeCadResult(payload, entry.string());
  if (!model) return std::nullopt;
  model->source = source;
  std::error_code ec;
  fs::last_write_time(entry, fs::file_time_type::clock::now(), ec);  // recently used
  return std::move(*model);
}

// Keeps the kMaxEntries most recently used files, within kMaxBytes.
void Prune(const fs::path& dir) {
  struct Entry {
    fs::path path;
    fs::file_time_type used;
    std::uintmax_t bytes;
  };
  std::vector<Entry> entries;
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    if (it->path().extension() != ".plcad") continue;
    std::error_code e1, e2;
    const auto used = it->last_write_time(e1);
    const auto bytes = it->file_size(e2);
    if (!e1 && !e2) entries.push_back({it->path(), used, bytes});
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.used > b.used; });
  std::uintmax_t total = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    total += entries[i].bytes;
    if (i >= kMaxEntries || total > kMaxBytes) fs::remove(entries[i].path, ec);
  }
}

// Best effort: a cache that cannot be written costs the next read its speed, nothing else.
void WriteEntry(const fs::path& dir, const fs::path& entry, const CadModel& model) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return;
  const std::string payload = EncodeCadResult(model);
  const std::uint64_t size = payload.size(), check = Hash(payload, 0x706c636164ull);
  std::random_device random;
  const fs::path temp =
      entry.string() + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(random());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(&size), 8);
    out.write(reinterpret_cast<const char*>(&check), 8);
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.close();
    if (!out) {
      fs::remove(temp, ec);
      return;
    }
  }
  fs::rename(temp, entry, ec);
  if (ec) {
    fs::remove(temp, ec);
    return;
  }
  Prune(dir);
}

Result<CadModel> ReadModel(const fs::path& path, const CadLoadOptions& options) {
  return options.isolate ? LoadCadModelIsolated(path, options)
                         : LoadCadModelInProcess(path, options);
}

}  // namespace

fs::path DefaultCadCacheDir() {
  if (const char* dir = std::getenv("PLUMBLINE_CACHE_DIR"); dir && *dir) return fs::path(dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "plumbline";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "plumbline";
  return {};
}

Result<CadModel> LoadCadModel(const fs::path& path, const CadLoadOptions& options) {
  const Status valid = options.Check();  // a precondition, as in LoadCadModelInProcess
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  if (options.cache_dir.empty()) return ReadModel(path, options);
  // Anything wrong with the file itself (missing, a folder, unreadable) is the reader's to say.
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return ReadModel(path, options);
  const std::optional<std::string> bytes = ReadWhole(path);
  if (!bytes) return ReadModel(path, options);
  const std::string context = Context(path, options);
  const std::uint64_t key[2] = {Hash(*bytes, 1) ^ Hash(context, 3),
                                Hash(*bytes, 2) ^ Hash(context, 4)};
  const fs::path entry = options.cache_dir / (Hex(key[0]) + Hex(key[1]) + ".plcad");
  if (std::optional<CadModel> cached = ReadEntry(entry, path.string())) return std::move(*cached);
  Result<CadModel> model = ReadModel(path, options);
  if (model) WriteEntry(options.cache_dir, entry, *model);
  return model;
}

}  // namespace plumbline
