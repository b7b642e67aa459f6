// The model cache (CadLoadOptions::cache_dir, src/cad/cad_cache.cpp): a second read of the same
// file comes from the cache and is the same model; a changed file, other options or a damaged
// cache file are read again; an unwritable cache costs nothing but its speed; the folder keeps
// its 16 most recently used. "Came from the cache" is shown by a read time limit no read could
// meet (a millisecond, for a model read in a child process): only a cached model gets through.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "plumbline/cad/cad_io.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

class CadCache : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("plumbline_cadcache_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "models");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A two-element OBJ; `x` moves one vertex, so that each x is another file.
  fs::path WriteModel(const std::string& name, double x = 1.0) {
    const fs::path file = dir_ / "models" / name;
    std::ofstream out(file);
    out << "o wall\nv 0 0 0\nv " << x << " 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n"
        << "o slab\nv 0 0 1\nv 1 0 1\nv 1 1 1\nf 5 6 7\n";
    return file;
  }
  CadLoadOptions Cached() const {
    CadLoadOptions o;
    o.cache_dir = dir_ / "cache";
    return o;
  }
  // Reads with a time limit that only the cache can meet.
  Result<CadModel> FromCacheOnly(const fs::path& file, CadLoadOptions o) const {
    o.read_timeout_s = 0.001;
    return LoadCadModel(file, o);
  }
  int Entries() const {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / "cache", ec))
      n += e.path().extension() == ".plcad";
    return n;
  }
  fs::path dir_;
};

void ExpectSameModel(const CadModel& a, const CadModel& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.up_axis, b.up_axis);
  EXPECT_EQ(a.metres_per_unit, b.metres_per_unit);
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t i = 0; i < a.elements.size(); ++i) {
    EXPECT_EQ(a.elements[i].name, b.elements[i].name);
    EXPECT_EQ(a.elements[i].vertices, b.elements[i].vertices);
    EXPECT_EQ(a.elements[i].triangles, b.elements[i].triangles);
    EXPECT_EQ(a.elements[i].triangle_material, b.elements[i].triangle_material);
  }
}

TEST_F(CadCache, TheSecondReadComesFromTheCacheAndIsTheSameModel) {
  const fs::path file = WriteModel("a.obj");
  ASSERT_FALSE(FromCacheOnly(file, Cached()).ok());  // nothing cached yet: the limit bites
  ASSERT_EQ(Entries(), 0);
  const auto first = LoadCadModel(file, Cached());
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(Entries(), 1);
  const auto second = FromCacheOnly(file, Cached());
  ASSERT_TRUE(second.ok()) << second.error().message;
  ExpectSameModel(*first, *second);
  CadLoadOptions uncached;
  uncached.cache_dir.clear();
  const auto read = LoadCadModel(file, uncached);
  ASSERT_TRUE(read.ok());
  ExpectSameModel(*read, *second);
  // The same bytes under another name: served, naming the file asked for.
  fs::copy_file(file, dir_ / "models" / "b.obj");
  const auto copy = FromCacheOnly(dir_ / "models" / "b.obj", Cached());
  ASSERT_TRUE(copy.ok());
  EXPECT_EQ(copy->source, (dir_ / "models" / "b.obj").string());
}

TEST_F(CadCache, AChangedFileOrOtherOptionsAreReadAgain) {
  const fs::path file = WriteModel("a.obj");
  ASSERT_TRUE(LoadCadModel(file, Cached()).ok());
  WriteModel("a.obj", 1.5);  // same name, size and path; one coordinate differs
  EXPECT_FALSE(FromCacheOnly(file, Cached()).ok());
  const auto changed = LoadCadModel(file, Cached());
  ASSERT_TRUE(changed.ok());
  EXPECT_DOUBLE_EQ(changed->elements[0].vertices[1].x(), 1.5);
  CadLoadOptions millimetres = Cached();
  millimetres.metres_per_unit = 0.001;
  EXPECT_FALSE(FromCacheOnly(file, millimetres).ok());
  const auto scaled = LoadCadModel(file, millimetres);
  ASSERT_TRUE(scaled.ok());
  EXPECT_DOUBLE_EQ(scaled->elements[0].vertices[1].x(), 0.0015);
  EXPECT_TRUE(FromCacheOnly(file, millimetres).ok());
  EXPECT_EQ(Entries(), 3);
}

TEST_F(CadCache, ADamagedCacheFileIsReadPastAndReplaced) {
  const fs::path file = WriteModel("a.obj");
  const auto first = LoadCadModel(file, Cached());
  ASSERT_TRUE(first.ok());
  fs::path entry;
  for (const auto& e : fs::directory_iterator(dir_ / "cache")) entry = e.path();
  const auto size = fs::file_size(entry);
  for (const std::uintmax_t at : {std::uintmax_t{3}, size / 2, size - 1}) {
    {
      std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(static_cast<std::streamoff>(at));
      const char byte = static_cast<char>(f.get());
      f.seekp(static_cast<std::streamoff>(at));
      f.put(static_cast<char>(~byte));  // every bit flipped
    }
    EXPECT_FALSE(FromCacheOnly(file, Cached()).ok()) << "byte " << at;
    const auto again = LoadCadModel(file, Cached());
    ASSERT_TRUE(again.ok());
    ExpectSameModel(*first, *again);
    EXPECT_TRUE(FromCacheOnly(file, Cached()).ok()) << "rewritten after byte " << at;
  }
  fs::resize_file(entry, size / 3);  // cut short
  EXPECT_FALSE(FromCacheOnly(file, Cached()).ok());
  EXPECT_TRUE(LoadCadModel(file, Cached()).ok());
}

TEST_F(CadCache, AnUnwritableCacheOnlyCostsItsSpeed) {
  const fs::path file = WriteModel("a.obj");
  std::ofstream(dir_ / "not-a-folder") << "x";
  CadLoadOptions o;
  o.cache_dir = dir_ / "not-a-folder" / "cache";
  const auto r = LoadCadModel(file, o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->elements.size(), 2u);
  // A missing file is still the reader's message, cache or not.
  const auto missing = LoadCadModel(dir_ / "models" / "none.obj", Cached());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("file not found"), std::string::npos);
}

TEST_F(CadCache, TheFolderKeepsItsSixteenMostRecentlyUsed) {
  const fs::path keep = WriteModel("keep.obj");
  ASSERT_TRUE(LoadCadModel(keep, Cached()).ok());
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(LoadCadModel(WriteModel("m" + std::to_string(i) + ".obj", 2.0 + i), Cached()).ok());
    ASSERT_TRUE(FromCacheOnly(keep, Cached()).ok()) << i;  // used again: stays
  }
  EXPECT_EQ(Entries(), 16);
  EXPECT_TRUE(FromCacheOnly(keep, Cached()).ok());
  EXPECT_FALSE(FromCacheOnly(dir_ / "models" / "m0.obj", Cached()).ok());  // the oldest went
}

}  // namespace
}  // namespace plumbline
