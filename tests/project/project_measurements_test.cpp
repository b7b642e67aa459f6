// Schema version 3: the engineer's measurements round trip bit for bit, a version 2 file (the same
// tables without measurements) still loads with none, a failed save keeps the previous list, and
// measurements that would not load are refused on save and on load.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

using test::ExecSql;
using test::ExpectErrorNaming;
using test::ExpectProjectsEqual;
using test::MakeSyntheticProject;
using test::ScratchDir;

TEST(ProjectMeasurements, ComeBackBitForBitInOrder) {
  ScratchDir dir;
  const ProjectData project = MakeSyntheticProject(30);
  ASSERT_EQ(project.measurements.size(), 2u);
  const auto file = dir / "m.plumbline";
  ASSERT_TRUE(SaveProject(project, file).ok());
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->schema_version, kProjectSchemaVersion);
  ExpectProjectsEqual(project, *back);
  EXPECT_EQ(back->measurements[0].id, 40);  // file order, not id order
  EXPECT_EQ(back->measurements[1].keyframe_id, 1000000000000);
}

// A version 2 file is a version 4 file without the measurements and region tables and with '2' in
// meta.
TEST(ProjectMeasurements, AVersion2FileLoadsWithNoneAndSavesAsVersion3) {
  ScratchDir dir;
  const auto file = dir / "v2.plumbline";
  ProjectData project = MakeSyntheticProject(20);
  ASSERT_TRUE(SaveProject(project, file).ok());
  ExecSql(file,
          "DROP TABLE measurements; DROP TABLE region; UPDATE meta SET value = '2' WHERE key = "
          "'schema_version';");
  const Result<ProjectData> v2 = LoadProject(file);
  ASSERT_TRUE(v2.ok()) << v2.error().message;
  EXPECT_EQ(v2->schema_version, 2);
  EXPECT_TRUE(v2->measurements.empty());
  ASSERT_EQ(v2->planes.size(), 3u);  // everything else is there

  ProjectData upgraded = *v2;
  upgraded.measurements = project.measurements;
  ASSERT_TRUE(SaveProject(upgraded, file).ok());
  const Result<ProjectData> v3 = LoadProject(file);
  ASSERT_TRUE(v3.ok()) << v3.error().message;
  upgraded.schema_version = kProjectSchemaVersion;
  ExpectProjectsEqual(upgraded, *v3);
}

TEST(ProjectMeasurements, AFailedSaveKeepsThePreviousList) {
  ScratchDir dir;
  const auto file = dir / "m.plumbline";
  const ProjectData first = MakeSyntheticProject(20);
  ASSERT_TRUE(SaveProject(first, file).ok());
  ProjectData more = first;
  more.measurements.push_back(first.measurements[0]);
  more.measurements.back().id = 77;
  // Table 8 is measurements: fail after it is written, before meta and COMMIT.
  ProjectSaveOptions options;
  options.fail_after_tables_for_test = 8;
  ExpectErrorNaming(SaveProject(more, file, options), file, "previous project is unchanged");
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->measurements.size(), 2u);
}

TEST(ProjectMeasurements, SaveRefusesMeasurementsThatWouldNotLoad) {
  ScratchDir dir;
  const auto file = dir / "bad.plumbline";
  const ProjectData good = MakeSyntheticProject(12);

  ProjectData twice = good;
  twice.measurements[1].id = twice.measurements[0].id;
  ExpectErrorNaming(SaveProject(twice, file), file, "measurement 40: id is used twice");

  ProjectData no_keyframe = good;
  no_keyframe.measurements[0].keyframe_id = 4;
  ExpectErrorNaming(SaveProject(no_keyframe, file), file,
                    "measurement 40: refers to keyframe 4, which is not there");

  ProjectData nan = good;
  nan.measurements[1].sigma_m = std::numeric_limits<double>::quiet_NaN();
  ExpectErrorNaming(SaveProject(nan, file), file, "measurement 9: a value is not finite");

  ProjectData negative = good;
  negative.measurements[0].distance_m = -1;
  ExpectErrorNaming(SaveProject(negative, file), file, "negative");
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ProjectMeasurements, DamagedRowsAreErrorsNamingTheFile) {
  ScratchDir dir;
  const auto file = dir / "damaged.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(12), file).ok());
  ExecSql(file, "UPDATE measurements SET keyframe_id = 999 WHERE id = 9;");
  ExpectErrorNaming(LoadProject(file), file, "measurement 9: refers to keyframe 999");

  ASSERT_TRUE(SaveProject(MakeSyntheticProject(12), file).ok());
  ExecSql(file, "UPDATE measurements SET distance_m = 'far' WHERE id = 40;");
  ExpectErrorNaming(LoadProject(file), file, "measurements row 1: column distance_m");

  ASSERT_TRUE(SaveProject(MakeSyntheticProject(12), file).ok());
  ExecSql(file, "DROP TABLE measurements;");  // a version 3 or later file must have it
  ExpectErrorNaming(LoadProject(file), file, "no such table: measurements");
}

}  // namespace
}  // namespace plumbline
