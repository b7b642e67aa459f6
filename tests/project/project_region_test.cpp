// Schema version 4's region table (the inspection region, paper Figure 2a): element names round
// trip in selection order, version 1 to 3 files load with an empty region and save as version 4
// with one, a failed save keeps the previous region, and regions that would not load are refused
// on save and on load.
#include <gtest/gtest.h>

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

TEST(ProjectRegion, ComesBackInSelectionOrder) {
  ScratchDir dir;
  const ProjectData project = MakeSyntheticProject(20);
  ASSERT_EQ(project.region.size(), 3u);
  const auto file = dir / "r.plumbline";
  ASSERT_TRUE(SaveProject(project, file).ok());
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ExpectProjectsEqual(project, *back);
  // The order the engineer added them, not name order ('IfcC' < 'IfcW').
  EXPECT_EQ(back->region.front(), project.region.front());
  EXPECT_EQ(back->region.back(), "IfcColumn_C1");
}

TEST(ProjectRegion, AnEmptyRegionIsAnEmptyTable) {
  ScratchDir dir;
  ProjectData project = MakeSyntheticProject(12);
  project.region.clear();
  const auto file = dir / "empty.plumbline";
  ASSERT_TRUE(SaveProject(project, file).ok());
  ExecSql(file, "INSERT INTO region VALUES (5, 'IfcSlab_1');");  // the table is there and writable
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->region, std::vector<std::string>{"IfcSlab_1"});
}

// Version 2 files have no region table: they load with an empty region, and saving one writes
// the current version with the region added (version 1: ProjectPlanes.AVersion1FileLoads...).
TEST(ProjectRegion, AVersion2FileLoadsWithNoneAndSavesAsTheCurrentVersionWithOne) {
  ScratchDir dir;
  const auto file = dir / "v2.plumbline";
  const ProjectData project = MakeSyntheticProject(20);
  ASSERT_TRUE(SaveProject(project, file).ok());
  ExecSql(file,
          "DROP TABLE measurements; DROP TABLE region; "
          "UPDATE meta SET value = '2' WHERE key = 'schema_version';");
  const Result<ProjectData> v2 = LoadProject(file);
  ASSERT_TRUE(v2.ok()) << v2.error().message;
  EXPECT_EQ(v2->schema_version, 2);
  EXPECT_TRUE(v2->region.empty());

  ProjectData upgraded = *v2;
  upgraded.region = {"IfcWindow_1", "IfcWindow_2"};
  ASSERT_TRUE(SaveProject(upgraded, file).ok());
  const Result<ProjectData> v3 = LoadProject(file);
  ASSERT_TRUE(v3.ok()) << v3.error().message;
  EXPECT_EQ(v3->schema_version, kProjectSchemaVersion);
  EXPECT_EQ(v3->region, upgraded.region);
}

// Version 3 files (measurements, no region) load with their measurements and an empty region.
TEST(ProjectRegion, AVersion3FileLoadsWithItsMeasurementsAndNoRegion) {
  ScratchDir dir;
  const auto file = dir / "v3.plumbline";
  const ProjectData project = MakeSyntheticProject(20);
  ASSERT_TRUE(SaveProject(project, file).ok());
  ExecSql(file, "DROP TABLE region; UPDATE meta SET value = '3' WHERE key = 'schema_version';");
  const Result<ProjectData> v3 = LoadProject(file);
  ASSERT_TRUE(v3.ok()) << v3.error().message;
  EXPECT_EQ(v3->schema_version, 3);
  EXPECT_TRUE(v3->region.empty());
  EXPECT_EQ(v3->measurements.size(), project.measurements.size());
}

TEST(ProjectRegion, AFailedSaveKeepsThePreviousRegion) {
  ScratchDir dir;
  const auto file = dir / "r.plumbline";
  const ProjectData first = MakeSyntheticProject(12);
  ASSERT_TRUE(SaveProject(first, file).ok());
  ProjectData changed = first;
  changed.region = {"IfcDoor_D1"};
  // Table 9 is region: fail after it is written, before meta and COMMIT.
  ProjectSaveOptions options;
  options.fail_after_tables_for_test = 9;
  ExpectErrorNaming(SaveProject(changed, file, options), file, "previous project is unchanged");
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->region, first.region);
}

TEST(ProjectRegion, SaveRefusesRegionsThatWouldNotLoad) {
  ScratchDir dir;
  const auto file = dir / "bad.plumbline";
  ProjectData twice = MakeSyntheticProject(12);
  twice.region.push_back(twice.region.front());
  ExpectErrorNaming(SaveProject(twice, file), file,
                    "region element 'IfcWindow_S1-03_2OLpx1mLH2DuRXoC$ZfVGc' is listed twice");
  ProjectData empty_name = MakeSyntheticProject(12);
  empty_name.region.insert(empty_name.region.begin() + 1, "");
  ExpectErrorNaming(SaveProject(empty_name, file), file, "region entry 1 is an empty element name");
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ProjectRegion, DamagedRowsAreErrorsNamingTheFile) {
  ScratchDir dir;
  const auto file = dir / "damaged.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(12), file).ok());
  ExecSql(file, "UPDATE region SET element = X'4142' WHERE ordinal = 1;");  // a blob: TEXT affinity
                                                                            // keeps it one
  ExpectErrorNaming(LoadProject(file), file, "region row 2: column element");

  ASSERT_TRUE(SaveProject(MakeSyntheticProject(12), file).ok());
  ExecSql(file, "UPDATE region SET element = '' WHERE ordinal = 0;");
  ExpectErrorNaming(LoadProject(file), file, "region entry 0 is an empty element name");

  ASSERT_TRUE(SaveProject(MakeSyntheticProject(12), file).ok());
  ExecSql(file, "DROP TABLE region;");  // a version 4 file must have it
  ExpectErrorNaming(LoadProject(file), file, "no such table: region");
}

}  // namespace
}  // namespace plumbline
