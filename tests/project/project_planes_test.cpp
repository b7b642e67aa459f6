// Schema version 2: planes and the point-plane assignment round trip bit for bit, a version 1 file
// (frozen here as the SQL a version 1 build wrote) still loads, with no planes, and damaged plane
// data is an error naming the file, on load and on save.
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

TEST(ProjectPlanes, PlanesAndAssignmentComeBackBitForBit) {
  ScratchDir dir;
  const ProjectData project = MakeSyntheticProject(200);
  ASSERT_EQ(project.planes.size(), 3u);
  ASSERT_EQ(project.point_plane.size(), 200u);
  const auto file = dir / "planes.plumbline";
  ASSERT_TRUE(SaveProject(project, file).ok());
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->schema_version, kProjectSchemaVersion);
  ExpectProjectsEqual(project, *back);
  EXPECT_EQ(back->point_plane[3], -1);
  EXPECT_EQ(back->planes[1].inlier_count, 50);
}

// "Fitted, nothing found" (every point -1) and "never fitted" (empty) are different projects.
TEST(ProjectPlanes, AFitThatFoundNoPlaneIsNotTheSameAsNoFit) {
  ScratchDir dir;
  ProjectData none_found = MakeSyntheticProject(30);
  none_found.planes.clear();
  none_found.point_plane.assign(30, -1);
  const auto file = dir / "none.plumbline";
  ASSERT_TRUE(SaveProject(none_found, file).ok());
  Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ExpectProjectsEqual(none_found, *back);

  ProjectData never = none_found;
  never.point_plane.clear();
  ASSERT_TRUE(SaveProject(never, file).ok());
  back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->point_plane.empty());
  ExpectProjectsEqual(never, *back);
}

// Exactly what a version 1 build wrote: its DDL and rows. Values are exact in decimal, so that
// SQLite's text-to-double conversion cannot blur the comparison.
constexpr const char* kVersion1File = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL);
CREATE TABLE cameras (
  id INTEGER PRIMARY KEY, ordinal INTEGER NOT NULL UNIQUE, width INTEGER NOT NULL,
  height INTEGER NOT NULL, fx REAL NOT NULL, fy REAL NOT NULL, cx REAL NOT NULL, cy REAL NOT NULL,
  k1 REAL NOT NULL, k2 REAL NOT NULL, p1 REAL NOT NULL, p2 REAL NOT NULL, k3 REAL NOT NULL);
CREATE TABLE keyframes (
  id INTEGER PRIMARY KEY, ordinal INTEGER NOT NULL UNIQUE, image TEXT NOT NULL,
  timestamp REAL NOT NULL, camera_id INTEGER NOT NULL REFERENCES cameras(id),
  cam_from_map_qw REAL NOT NULL, cam_from_map_qx REAL NOT NULL,
  cam_from_map_qy REAL NOT NULL, cam_from_map_qz REAL NOT NULL,
  cam_from_map_tx REAL NOT NULL, cam_from_map_ty REAL NOT NULL, cam_from_map_tz REAL NOT NULL,
  cam_from_cad_qw REAL, cam_from_cad_qx REAL, cam_from_cad_qy REAL, cam_from_cad_qz REAL,
  cam_from_cad_tx REAL, cam_from_cad_ty REAL, cam_from_cad_tz REAL);
CREATE TABLE map_points (
  id INTEGER PRIMARY KEY, ordinal INTEGER NOT NULL UNIQUE,
  map_x REAL NOT NULL, map_y REAL NOT NULL, map_z REAL NOT NULL, cad_x REAL, cad_y REAL, cad_z REAL,
  reference_keyframe INTEGER REFERENCES keyframes(id),
  r INTEGER NOT NULL, g INTEGER NOT NULL, b INTEGER NOT NULL);
CREATE TABLE observations (
  point_id INTEGER NOT NULL REFERENCES map_points(id), ordinal INTEGER NOT NULL,
  keyframe_id INTEGER NOT NULL REFERENCES keyframes(id), u REAL NOT NULL, v REAL NOT NULL,
  PRIMARY KEY (point_id, ordinal)) WITHOUT ROWID;
CREATE TABLE registration (
  id INTEGER PRIMARY KEY CHECK (id = 1), method TEXT NOT NULL, scale REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  tx REAL NOT NULL, ty REAL NOT NULL, tz REAL NOT NULL, report_json TEXT NOT NULL);
CREATE INDEX observations_by_keyframe ON observations (keyframe_id);
INSERT INTO cameras VALUES (1, 0, 640, 480, 500, 500, 319.5, 239.5, -0.125, 0, 0, 0, 0);
INSERT INTO keyframes VALUES (10, 0, 'a.png', 0.5, 1, 1, 0, 0, 0, 0.25, 0, 0,
                              1, 0, 0, 0, 1.5, 2, 3);
INSERT INTO keyframes VALUES (20, 1, 'b.png', 1.5, 1, 0.5, 0.5, 0.5, 0.5, 0, 1, 0,
                              0.5, 0.5, 0.5, 0.5, 1, 2.25, 3);
INSERT INTO map_points VALUES (7, 0, 1, 2, 3, 3.5, 6, 9, 10, 255, 128, 0);
INSERT INTO map_points VALUES (5, 1, -1, 0.75, 8, -0.5, 3.5, 27, NULL, 1, 2, 3);
INSERT INTO observations VALUES (7, 0, 10, 100.5, 200.25);
INSERT INTO observations VALUES (7, 1, 20, 300, 400.75);
INSERT INTO observations VALUES (5, 0, 20, 12.5, 13.5);
INSERT INTO registration VALUES (1, 'paper', 3, 1, 0, 0, 0, 0.5, 0, 0, '{"method": "paper"}');
INSERT INTO meta VALUES ('format', 'plumbline-project'), ('schema_version', '1'),
  ('site_dir', 'site'), ('cad_model', 'model.ifc'), ('images_dir', 'images'),
  ('written_by', 'plumbline 0.1.0');
)sql";

TEST(ProjectPlanes, AVersion1FileLoadsWithNoPlanesAndSavesAsTheCurrentVersion) {
  ScratchDir dir;
  const auto file = dir / "v1.plumbline";
  ExecSql(file, kVersion1File);
  const Result<ProjectData> v1 = LoadProject(file);
  ASSERT_TRUE(v1.ok()) << v1.error().message;
  EXPECT_EQ(v1->schema_version, 1);
  EXPECT_TRUE(v1->planes.empty());
  EXPECT_TRUE(v1->point_plane.empty());
  EXPECT_TRUE(v1->region.empty());  // schema version 4's region table is not there either
  ASSERT_TRUE(v1->registered);
  EXPECT_EQ(v1->registration.method, "paper");
  EXPECT_EQ(v1->registration.cad_from_map.scale, 3.0);
  ASSERT_EQ(v1->map.points.size(), 2u);
  EXPECT_EQ(v1->map.points[1].id, 5);
  EXPECT_EQ(v1->map.points[1].reference_keyframe, -1);
  EXPECT_EQ(v1->point_in_cad[1], Eigen::Vector3d(-0.5, 3.5, 27));
  ASSERT_EQ(v1->map.points[0].observations.size(), 2u);
  EXPECT_EQ(v1->map.points[0].observations[1].pixel, Eigen::Vector2d(300, 400.75));
  EXPECT_EQ(v1->keyframe_cam_from_cad[1].translation, Eigen::Vector3d(1, 2.25, 3));
  EXPECT_EQ(v1->map.cameras[0].k1, -0.125);

  // Saving upgrades: the file is the current version, with the same content and now room for
  // planes.
  ProjectData upgraded = *v1;
  upgraded.planes.assign(1, ProjectPlane{});
  upgraded.planes[0].inlier_count = 1;
  upgraded.planes[0].bounds.extend(upgraded.point_in_cad[0]);
  upgraded.point_plane = {0, -1};
  ASSERT_TRUE(SaveProject(upgraded, file).ok());
  const Result<ProjectData> v2 = LoadProject(file);
  ASSERT_TRUE(v2.ok()) << v2.error().message;
  upgraded.schema_version = kProjectSchemaVersion;
  ExpectProjectsEqual(upgraded, *v2);
}

// A good version 2 project with planes, edited by `sql`, and the words the error must contain
// besides the file name.
struct PlaneDamage {
  const char* name;
  const char* sql;
  const char* expect;
};

// SQLite refuses NULL in NOT NULL columns: a copy of planes without constraints first, as another
// tool might have written it.
#define UNCONSTRAINED_PLANES \
  "CREATE TABLE t AS SELECT * FROM planes; DROP TABLE planes; ALTER TABLE t RENAME TO planes;"

const PlaneDamage kPlaneDamages[] = {
    {"PlaneIndexTooLarge", "UPDATE map_points SET plane = 3 WHERE ordinal = 0;",
     "plane 3 is not -1 (outlier) or one of the 3 planes"},
    {"PlaneIndexBelowMinusOne", "UPDATE map_points SET plane = -2 WHERE ordinal = 3;",
     "plane -2 is not -1"},
    {"InlierCountTooHigh", "UPDATE planes SET inlier_count = inlier_count + 1 WHERE id = 1;",
     "plane 1: inlier_count is 11 but 10 map points are assigned to it"},
    {"PointMovedToOutliers", "UPDATE map_points SET plane = -1 WHERE ordinal = 0;",
     "plane 0: inlier_count is 10 but 9"},
    {"GapInPlaneIds", "UPDATE planes SET id = 7 WHERE id = 2;", "planes row 3: id 7, expected 2"},
    {"InfiniteNormal", "UPDATE planes SET nx = 9e999 WHERE id = 0;",
     "plane 0: a value is not finite"},
    {"InfiniteBounds", "UPDATE planes SET max_z = -9e999 WHERE id = 2;",
     "plane 2: a value is not finite"},
    // SQLite stores a NaN as NULL, so a NaN in a file reads as NULL.
    {"NullOffset", UNCONSTRAINED_PLANES "UPDATE planes SET offset = NULL WHERE id = 1;",
     "planes row 2: column offset is NULL"},
    {"NonUnitNormal", "UPDATE planes SET nx = 0.5, ny = 0, nz = 0 WHERE id = 0;",
     "normal is not unit length"},
    {"TextInlierCount", "UPDATE planes SET inlier_count = 'many';", "expected an integer"},
    {"AssignmentPartlyNull", "UPDATE map_points SET plane = NULL WHERE ordinal = 5;",
     "map_points row 6: plane is NULL, but earlier points have one"},
    {"AssignmentMissingForPlanes", "UPDATE map_points SET plane = NULL;",
     "the point-plane assignment has 0 entries for 40 map points"},
    {"PlanesWithoutRegistration",
     "DELETE FROM registration; UPDATE map_points SET cad_x = NULL, cad_y = NULL, cad_z = NULL;"
     "UPDATE keyframes SET cam_from_cad_qw = NULL, cam_from_cad_qx = NULL, cam_from_cad_qy = NULL,"
     " cam_from_cad_qz = NULL, cam_from_cad_tx = NULL, cam_from_cad_ty = NULL, "
     "cam_from_cad_tz = NULL;",
     "but the project is not registered"},
    {"MissingPlanesTable", "DROP TABLE planes;", "table planes: no such table: planes"},
    {"MissingPlaneColumn",
     "CREATE TABLE t AS SELECT id, ordinal, map_x, map_y, map_z, cad_x, cad_y, cad_z, "
     "reference_keyframe, r, g, b FROM map_points; DROP TABLE map_points; "
     "ALTER TABLE t RENAME TO map_points;",
     "no such column: plane"},
};

class LoadDamagedPlanes : public ::testing::TestWithParam<PlaneDamage> {};

TEST_P(LoadDamagedPlanes, IsAnErrorNamingTheFileAndTheProblem) {
  ScratchDir dir;
  const auto file = dir / "damaged.plumbline";
  const ProjectData project = MakeSyntheticProject();
  ASSERT_EQ(project.planes[0].inlier_count, 10);  // the messages above count on these
  ASSERT_EQ(project.planes[1].inlier_count, 10);
  ASSERT_TRUE(SaveProject(project, file).ok());
  ExecSql(file, GetParam().sql);
  ExpectErrorNaming(LoadProject(file), file, GetParam().expect);
}

INSTANTIATE_TEST_SUITE_P(Cases, LoadDamagedPlanes, ::testing::ValuesIn(kPlaneDamages),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ProjectPlanes, SaveRefusesPlanesThatWouldNotLoad) {
  ScratchDir dir;
  const auto file = dir / "bad.plumbline";
  const ProjectData good = MakeSyntheticProject(12);

  ProjectData nan = good;
  nan.planes[2].offset = std::numeric_limits<double>::quiet_NaN();
  ExpectErrorNaming(SaveProject(nan, file), file, "plane 2: a value is not finite");

  ProjectData bad_index = good;
  bad_index.point_plane[4] = 3;
  ExpectErrorNaming(SaveProject(bad_index, file), file, "plane 3 is not -1");

  ProjectData count = good;
  count.planes[0].inlier_count = 2;
  ExpectErrorNaming(SaveProject(count, file), file, "inlier_count is 2 but 3");

  ProjectData short_assignment = good;
  short_assignment.point_plane.pop_back();
  ExpectErrorNaming(SaveProject(short_assignment, file), file, "11 entries for 12 map points");

  ProjectData unregistered = MakeSyntheticProject(12, /*registered=*/false);
  unregistered.point_plane.assign(12, -1);
  ExpectErrorNaming(SaveProject(unregistered, file), file, "not registered");
  EXPECT_TRUE(dir.Entries().empty());
}

}  // namespace
}  // namespace plumbline
