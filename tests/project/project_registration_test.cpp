// The registration record's typed fields (schema version 6): saved in registration_details, read
// from an older file's report_json once, refused when the row is missing.
#include <gtest/gtest.h>

#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

using test::ExecSql;

TEST(ProjectRegistration, TypedFieldsSurviveASave) {
  test::ScratchDir dir;
  ProjectData p = test::MakeSyntheticProject(10, /*registered=*/true);
  ASSERT_TRUE(SaveProject(p, dir / "p.plumbline").ok());
  const Result<ProjectData> back = LoadProject(dir / "p.plumbline");
  ASSERT_TRUE(back.ok()) << back.error().message;
  test::ExpectProjectsEqual(p, *back);
  EXPECT_GT(back->registration.scale_sigma_rel, 0);
  EXPECT_EQ(back->registration.keyframe0, p.map.keyframes[1].id);
}

// A version 5 file kept the sigmas and the keyframes only in its report.
TEST(ProjectRegistration, AVersion5FileTakesThemFromItsReport) {
  test::ScratchDir dir;
  ProjectData p = test::MakeSyntheticProject(10, /*registered=*/true);
  p.registration.report_json =
      R"({"keyframes": [7, 9], "uncertainty": {"scale_sigma_rel": 0.000125, "rotation_sigma_deg": 0.0042,)"
      R"( "translation_sigma_m": 0.0031}})";
  const auto file = dir / "v5.plumbline";
  ASSERT_TRUE(SaveProject(p, file).ok());
  ExecSql(
      file,
      "DROP TABLE registration_details; UPDATE meta SET value = '5' WHERE key = 'schema_version';");
  Result<ProjectData> v5 = LoadProject(file);
  ASSERT_TRUE(v5.ok()) << v5.error().message;
  EXPECT_EQ(v5->schema_version, 5);
  EXPECT_EQ(v5->registration.scale_sigma_rel, 0.000125);
  EXPECT_EQ(v5->registration.rotation_sigma_deg, 0.0042);
  EXPECT_EQ(v5->registration.translation_sigma_m, 0.0031);
  EXPECT_EQ(v5->registration.keyframe0, 7);
  EXPECT_EQ(v5->registration.keyframe1, 9);
  // Saved again it is a version 6 file with the fields in their own columns.
  ASSERT_TRUE(SaveProject(*v5, file).ok());
  Result<ProjectData> v6 = LoadProject(file);
  ASSERT_TRUE(v6.ok()) << v6.error().message;
  EXPECT_EQ(v6->schema_version, kProjectSchemaVersion);
  EXPECT_EQ(v6->registration.translation_sigma_m, 0.0031);
  EXPECT_EQ(v6->registration.keyframe1, 9);
}

// An older report without them (the paper method, or a report from before the refinement) leaves
// them unknown: no sigmas, no keyframes.
TEST(ProjectRegistration, AVersion5ReportWithoutThemLeavesThemUnknown) {
  test::ScratchDir dir;
  ProjectData p = test::MakeSyntheticProject(10, /*registered=*/true);
  p.registration.report_json = R"({"method": "paper"})";
  const auto file = dir / "v5.plumbline";
  ASSERT_TRUE(SaveProject(p, file).ok());
  ExecSql(
      file,
      "DROP TABLE registration_details; UPDATE meta SET value = '5' WHERE key = 'schema_version';");
  Result<ProjectData> v5 = LoadProject(file);
  ASSERT_TRUE(v5.ok()) << v5.error().message;
  EXPECT_EQ(v5->registration.scale_sigma_rel, 0);
  EXPECT_EQ(v5->registration.keyframe0, -1);
}

TEST(ProjectRegistration, AVersion6FileWithoutTheRowIsRefused) {
  test::ScratchDir dir;
  const ProjectData p = test::MakeSyntheticProject(10, /*registered=*/true);
  const auto file = dir / "p.plumbline";
  ASSERT_TRUE(SaveProject(p, file).ok());
  ExecSql(file, "DELETE FROM registration_details;");
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.error().message.find("registration_details"), std::string::npos)
      << back.error().message;
}

}  // namespace
}  // namespace plumbline
