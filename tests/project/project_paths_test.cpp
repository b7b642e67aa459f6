// Where a project's inputs are stored: relative to the project file when they share a folder,
// absolute when only the root is shared; and resolved back against the project file.
#include "plumbline/project/project_paths.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

TEST(ProjectPaths, RelativeWhenAFolderIsShared) {
  EXPECT_EQ(PortableInputPath("/work/sites/tiny/cad/model.glb", "/work/sites/tiny/p.plumbline"),
            "cad/model.glb");
  EXPECT_EQ(PortableInputPath("/work/sites/tiny/images", "/work/projects/p.plumbline"),
            "../sites/tiny/images");
  EXPECT_EQ(PortableInputPath("/work/sites/./tiny/../tiny/images", "/work/p.plumbline"),
            "sites/tiny/images");
  EXPECT_EQ(PortableInputPath("/work/p", "/work/p/p.plumbline"), ".");
}

TEST(ProjectPaths, AbsoluteWhenOnlyTheRootIsShared) {
  EXPECT_EQ(PortableInputPath("/data/model.ifc", "/work/p.plumbline"), "/data/model.ifc");
  EXPECT_EQ(PortableInputPath("/model.ifc", "/work/p.plumbline"), "/model.ifc");
  EXPECT_EQ(PortableInputPath("", "/work/p.plumbline"), "");
}

TEST(ProjectPaths, ResolvedAgainstTheProjectFile) {
  EXPECT_EQ(ResolveInputPath("cad/model.glb", "/work/sites/tiny/p.plumbline"),
            fs::path("/work/sites/tiny/cad/model.glb"));
  EXPECT_EQ(ResolveInputPath("../images", "/work/projects/p.plumbline"), fs::path("/work/images"));
  EXPECT_EQ(ResolveInputPath("/data/m.ifc", "/work/p.plumbline"), fs::path("/data/m.ifc"));
  EXPECT_EQ(ResolveInputPath("", "/work/p.plumbline"), fs::path());
  // A relative project file resolves against the working folder first.
  EXPECT_EQ(ResolveInputPath("images", "p.plumbline"),
            (fs::current_path() / "images").lexically_normal());
}

TEST(ProjectPaths, RoundTripThroughAMovedProject) {
  // Stored relative, the input is found again after project and input move together.
  const std::string stored = PortableInputPath("/a/site/cad/model.glb", "/a/site/p.plumbline");
  EXPECT_EQ(ResolveInputPath(stored, "/b/elsewhere/site/p.plumbline"),
            fs::path("/b/elsewhere/site/cad/model.glb"));
}

TEST(ProjectPaths, MapSourceAndFingerprintAreKept) {
  test::ScratchDir dir;
  ProjectData p = test::MakeSyntheticProject(10, /*registered=*/false);
  p.map_source = "map/colmap";
  p.cad_fingerprint = "12 elements, names 0123456789abcdef";
  ASSERT_TRUE(SaveProject(p, dir / "p.plumbline").ok());
  const Result<ProjectData> back = LoadProject(dir / "p.plumbline");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->map_source, p.map_source);
  EXPECT_EQ(back->cad_fingerprint, p.cad_fingerprint);
}

TEST(ProjectPaths, AVersion4FileLoadsWithNoChecksAndSavesAsVersion5) {
  test::ScratchDir dir;
  ProjectData p = test::MakeSyntheticProject(10, /*registered=*/true);
  for (const Keyframe& k : p.map.keyframes)
    p.keyframe_checks.push_back({k.id, "agrees", 2, 2, 10, 9, "fine"});
  const fs::path file = dir / "v4.plumbline";
  ASSERT_TRUE(SaveProject(p, file).ok());
  {  // A version 4 file: no keyframe_checks table, '4' in meta.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(
        sqlite3_exec(
            db,
            "DROP TABLE keyframe_checks; UPDATE meta SET value = '4' WHERE key = 'schema_version';",
            nullptr, nullptr, nullptr),
        SQLITE_OK);
    sqlite3_close(db);
  }
  Result<ProjectData> v4 = LoadProject(file);
  ASSERT_TRUE(v4.ok()) << v4.error().message;
  EXPECT_EQ(v4->schema_version, 4);
  EXPECT_TRUE(v4->keyframe_checks.empty());
  EXPECT_EQ(v4->map.keyframes.size(), p.map.keyframes.size());
  ASSERT_TRUE(SaveProject(*v4, file).ok());
  Result<ProjectData> v5 = LoadProject(file);
  ASSERT_TRUE(v5.ok()) << v5.error().message;
  EXPECT_EQ(v5->schema_version, kProjectSchemaVersion);
  // And the checks of a version 5 file come back as saved; a wrong count is refused.
  ASSERT_TRUE(SaveProject(p, file).ok());
  Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  test::ExpectProjectsEqual(p, *back);
  p.keyframe_checks.pop_back();
  const Status refused = SaveProject(p, dir / "bad.plumbline");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("one per keyframe"), std::string::npos)
      << refused.error().message;
}

}  // namespace
}  // namespace plumbline
