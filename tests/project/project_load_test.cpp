// LoadProject on everything that is not a good project: each case is an error naming the file and
// saying what is wrong, never a crash; and loading never creates or modifies a file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using test::ExecSql;
using test::ExpectErrorNaming;
using test::MakeSyntheticProject;
using test::ReadBytes;
using test::ScratchDir;

TEST(LoadProject, MissingFileIsAnErrorAndIsNotCreated) {
  ScratchDir dir;
  const auto file = dir / "nowhere.plumbline";
  ExpectErrorNaming(LoadProject(file), file, "not found");
  EXPECT_TRUE(dir.Entries().empty());
  ExpectErrorNaming(LoadProject(dir.path()), dir.path(), "folder");
}

TEST(LoadProject, TextAndEmptyFilesAreNotProjects) {
  ScratchDir dir;
  const auto text = dir / "notes.plumbline";
  test::WriteBytes(text, "this is not a database, just long enough to have a header.........\n");
  ExpectErrorNaming(LoadProject(text), text, "not a SQLite database");
  const auto empty = dir / "empty.plumbline";
  test::WriteBytes(empty, "");
  ExpectErrorNaming(LoadProject(empty), empty, "not a plumbline project");
  EXPECT_EQ(fs::file_size(empty), 0u);  // a read-only open did not turn it into a database
}

TEST(LoadProject, TruncatedFilesAreRefused) {
  ScratchDir dir;
  const auto good = dir / "good.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(3000), good).ok());
  const std::string bytes = ReadBytes(good);
  ASSERT_GT(bytes.size(), 3u * 4096);
  const std::size_t sizes[] = {16,
                               99,
                               100,
                               4096,
                               4097,
                               bytes.size() / 3,
                               bytes.size() / 2,
                               bytes.size() - 4096,
                               bytes.size() - 1};
  for (std::size_t size : sizes) {
    SCOPED_TRACE("truncated to " + std::to_string(size) + " of " + std::to_string(bytes.size()));
    const auto cut = dir / "cut.plumbline";
    test::WriteBytes(cut, bytes.substr(0, size));
    ExpectErrorNaming(LoadProject(cut), cut);
  }
}

TEST(LoadProject, SqliteDatabasesOfOtherProgramsAreNotProjects) {
  ScratchDir dir;
  const auto colmap = dir / "database.db";
  ExecSql(colmap, "CREATE TABLE images (image_id INTEGER PRIMARY KEY, name TEXT);");
  ExpectErrorNaming(LoadProject(colmap), colmap, "not a plumbline project (no meta table)");
  const auto other = dir / "other.db";
  ExecSql(other, "CREATE TABLE meta (key TEXT, value TEXT); INSERT INTO meta VALUES ('x', 'y');");
  ExpectErrorNaming(LoadProject(other), other, "meta.format is missing");
  ExecSql(other, "INSERT INTO meta VALUES ('format', 'colmap');");
  ExpectErrorNaming(LoadProject(other), other, "meta.format is 'colmap'");
}

TEST(LoadProject, SchemaVersionsThisBuildDoesNotReadSaySoAndWhatToDo) {
  ScratchDir dir;
  const auto file = dir / "site.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  ExecSql(file, "UPDATE meta SET value = '0' WHERE key = 'schema_version';");
  ExpectErrorNaming(LoadProject(file), file, "schema version 0");
  ExpectErrorNaming(LoadProject(file), file, "is older than this build reads");
  ExpectErrorNaming(LoadProject(file), file, "plumbline register");
  ExecSql(file, "UPDATE meta SET value = '99' WHERE key = 'schema_version';");
  ExpectErrorNaming(LoadProject(file), file, "schema version 99");
  ExpectErrorNaming(LoadProject(file), file,
                    "is newer than this build reads (" + std::to_string(kProjectSchemaVersion) +
                        "): update plumbline");
  ExpectErrorNaming(LoadProject(file), file, "written by plumbline");
  ExecSql(file, "UPDATE meta SET value = '1a' WHERE key = 'schema_version';");
  ExpectErrorNaming(LoadProject(file), file, "not an integer");
  ExecSql(file, "DELETE FROM meta WHERE key = 'schema_version';");
  ExpectErrorNaming(LoadProject(file), file, "schema_version");
}

// A good project edited by `sql` (as a hand edit or a buggy tool would) and the words the error
// must contain besides the file name.
struct Damage {
  const char* name;
  const char* sql;
  const char* expect;
};

// SQLite refuses NULL in NOT NULL columns, so these cases first swap in a copy of the table
// without constraints, as another tool might have written it.
#define UNCONSTRAINED(table)                                     \
  "CREATE TABLE t AS SELECT * FROM " table "; DROP TABLE " table \
  "; ALTER TABLE t RENAME TO " table ";"

const Damage kDamages[] = {
    {"UnknownCamera", "UPDATE keyframes SET camera_id = 99 WHERE ordinal = 1;", "camera 99"},
    {"UnknownObservationKeyframe", "UPDATE observations SET keyframe_id = 777 WHERE ordinal = 1;",
     "keyframe 777"},
    {"UnknownReferenceKeyframe",
     "UPDATE map_points SET reference_keyframe = 778 WHERE ordinal = 2;", "reference keyframe 778"},
    {"UnknownPoint", "INSERT INTO observations VALUES (999999, 0, 7, 1.5, 2.5, 1);",
     "map point 999999"},
    {"NullTimestamp", UNCONSTRAINED("keyframes") "UPDATE keyframes SET timestamp = NULL;",
     "column timestamp is NULL"},
    {"NullPointX",
     UNCONSTRAINED("map_points") "UPDATE map_points SET map_x = NULL WHERE ordinal = 3;",
     "map_points row 4: column map_xyz is NULL"},
    {"NullFocalLength", UNCONSTRAINED("cameras") "UPDATE cameras SET fy = NULL;",
     "column fy is NULL"},
    {"NullPixel", UNCONSTRAINED("observations") "UPDATE observations SET v = NULL;",
     "column v is NULL"},
    {"NullMethod", UNCONSTRAINED("registration") "UPDATE registration SET method = NULL;",
     "column method is NULL"},
    {"TextWhereANumberBelongs", "UPDATE map_points SET map_x = 'east' WHERE ordinal = 0;",
     "expected a number"},
    {"ColourOutOfRange", "UPDATE map_points SET g = 300 WHERE ordinal = 0;", "rgb = 300"},
    {"ZeroQuaternion",
     "UPDATE keyframes SET cam_from_map_qw = 0, cam_from_map_qx = 0, cam_from_map_qy = 0, "
     "cam_from_map_qz = 0 WHERE ordinal = 0;",
     "not a quaternion"},
    {"PartlyNullCadPose", "UPDATE keyframes SET cam_from_cad_qw = NULL WHERE ordinal = 0;",
     "cam_from_cad is partly NULL"},
    {"CadPoseMissingInRegisteredProject",
     "UPDATE keyframes SET cam_from_cad_qw = NULL, cam_from_cad_qx = NULL, cam_from_cad_qy = NULL, "
     "cam_from_cad_qz = NULL, cam_from_cad_tx = NULL, cam_from_cad_ty = NULL, cam_from_cad_tz = "
     "NULL;",
     "cam_from_cad is NULL in a registered project"},
    {"CadDataWithoutRegistration", "DELETE FROM registration;",
     "cam_from_cad is set but there is no registration"},
    {"MissingTable", "DROP TABLE observations;", "no such table: observations"},
    {"MissingMetaPath", "DELETE FROM meta WHERE key = 'images_dir';", "meta.images_dir is missing"},
};

class LoadDamagedProject : public ::testing::TestWithParam<Damage> {};

TEST_P(LoadDamagedProject, IsAnErrorNamingTheFileAndTheProblem) {
  ScratchDir dir;
  const auto file = dir / "damaged.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  ASSERT_TRUE(LoadProject(file).ok());
  ExecSql(file, GetParam().sql);
  ExpectErrorNaming(LoadProject(file), file, GetParam().expect);
}

INSTANTIATE_TEST_SUITE_P(Cases, LoadDamagedProject, ::testing::ValuesIn(kDamages),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(LoadProject, NeverModifiesTheFile) {
  ScratchDir dir;
  const auto file = dir / "site.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  const std::string before = ReadBytes(file);
  const fs::file_time_type mtime = fs::last_write_time(file);
  fs::permissions(file, fs::perms::owner_read);  // a read-only file loads: nothing is written
  const Result<ProjectData> back = LoadProject(file);
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(ReadBytes(file), before);
  EXPECT_EQ(fs::last_write_time(file), mtime);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"site.plumbline"});  // no journal either
}

}  // namespace
}  // namespace plumbline
