// SaveProject's promises: a save replaces the file whole, a failed save changes nothing (old file
// byte-identical and loadable, or no file at a new path), and files that are not ours are left
// alone.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using test::ExecSql;
using test::ExpectErrorNaming;
using test::ExpectProjectsEqual;
using test::MakeSyntheticProject;
using test::ReadBytes;
using test::ScratchDir;

// ProjectSaveOptions::fail_after_tables_for_test from 0 (before the first table) to 11 (every
// table written, meta included, before the stamp and COMMIT).
constexpr int kTables = 11;

ProjectData SecondProject() {
  ProjectData p = MakeSyntheticProject(12, /*registered=*/false);
  p.site_dir = "another/site";
  p.map.points.pop_back();
  return p;
}

TEST(SaveProject, SavingOverAProjectReplacesIt) {
  ScratchDir dir;
  const auto file = dir / "site.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  const ProjectData second = SecondProject();
  const Status saved = SaveProject(second, file);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ExpectProjectsEqual(second, *back);  // nothing of the first project is left (registration incl.)
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"site.plumbline"});
}

TEST(SaveProject, FailedSaveLeavesThePreviousFileByteIdenticalAndLoadable) {
  ScratchDir dir;
  const auto file = dir / "site.plumbline";
  const ProjectData first = MakeSyntheticProject();
  ASSERT_FALSE(first.planes.empty());  // the old content includes planes and their assignment
  ASSERT_TRUE(SaveProject(first, file).ok());
  const std::string before = ReadBytes(file);
  for (int n = 0; n <= kTables; ++n) {
    SCOPED_TRACE("fail after " + std::to_string(n) + " tables");
    ProjectSaveOptions options;
    options.fail_after_tables_for_test = n;
    ExpectErrorNaming(SaveProject(SecondProject(), file, options), file,
                      "previous project is unchanged");
    EXPECT_EQ(ReadBytes(file), before);
    const Result<ProjectData> back = LoadProject(file);
    ASSERT_TRUE(back.ok()) << back.error().message;
    ExpectProjectsEqual(first, *back);
    EXPECT_EQ(dir.Entries(), std::vector<std::string>{"site.plumbline"});  // no temp, no journal
  }
}

TEST(SaveProject, FailedSaveToANewPathLeavesNoProjectThere) {
  ScratchDir dir;
  const auto file = dir / "new.plumbline";
  for (int n = 0; n <= kTables; ++n) {
    SCOPED_TRACE("fail after " + std::to_string(n) + " tables");
    ProjectSaveOptions options;
    options.fail_after_tables_for_test = n;
    ExpectErrorNaming(SaveProject(MakeSyntheticProject(), file, options), file,
                      "nothing was written");
    EXPECT_FALSE(fs::exists(file));
    EXPECT_TRUE(dir.Entries().empty());
    ExpectErrorNaming(LoadProject(file), file, "not found");
  }
}

// A save killed with SIGKILL in the middle of its transaction: the project is untouched and
// loads; the next save clears the dead process's temporary file.
TEST(SaveProject, KilledSaveLeavesThePreviousProject) {
  ScratchDir dir;
  const auto file = dir / "site.plumbline";
  const ProjectData first = MakeSyntheticProject();
  ASSERT_TRUE(SaveProject(first, file).ok());
  const std::string before = ReadBytes(file);
  const ProjectData large = MakeSyntheticProject(150000, /*registered=*/true);  // ~1 s to save

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    (void)SaveProject(large, file);
    ::_exit(0);
  }
  // Kill as soon as the child's temporary database has content: it is inside the transaction,
  // long before its rename.
  // The wait is bounded by time, not by a count of polls: under AddressSanitizer (make sanitize)
  // the save is several times slower, and a count of 20000 polls ran out before the file grew.
  const fs::path temp = file.string() + ".saving-" + std::to_string(child);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool inside = false;
  while (!inside && std::chrono::steady_clock::now() < give_up) {
    std::error_code ec;
    inside = fs::exists(temp, ec) && fs::file_size(temp, ec) > 100000;
    if (!inside) ::usleep(200);
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the save finished before it was killed; test inconclusive";
  ASSERT_TRUE(inside) << "the temporary file never grew past 100 KB in 120 s";

  EXPECT_EQ(ReadBytes(file), before);
  // The half-written temporary is refused, without rolling its journal back (read-only load).
  ExpectErrorNaming(LoadProject(temp), temp, "hot journal");
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ExpectProjectsEqual(first, *back);
  // Opening the project removed the dead save's temporary file and its journal.
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"site.plumbline"});
  ASSERT_TRUE(SaveProject(SecondProject(), file).ok());
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"site.plumbline"});
}

TEST(SaveProject, RefusesToReplaceAFileThatIsNotAProject) {
  ScratchDir dir;
  const auto text = dir / "notes.txt";
  test::WriteBytes(text, "field notes, do not lose\n");
  ExpectErrorNaming(SaveProject(MakeSyntheticProject(), text), text, "not replacing it");
  EXPECT_EQ(ReadBytes(text), "field notes, do not lose\n");

  // A SQLite database of another program (a COLMAP database.db passed as --out by mistake).
  const auto colmap = dir / "database.db";
  ExecSql(colmap, "CREATE TABLE images (image_id INTEGER PRIMARY KEY, name TEXT);");
  const std::string before = ReadBytes(colmap);
  ExpectErrorNaming(SaveProject(MakeSyntheticProject(), colmap), colmap, "not a plumbline project");
  EXPECT_EQ(ReadBytes(colmap), before);

  ExpectErrorNaming(SaveProject(MakeSyntheticProject(), dir.path()), dir.path(),
                    "not replacing it");
}

TEST(SaveProject, ReplacesAnOlderSchemaButNotANewerOne) {
  ScratchDir dir;
  const auto file = dir / "site.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  ExecSql(file, "UPDATE meta SET value = '99' WHERE key = 'schema_version';");
  const std::string newer = ReadBytes(file);
  ExpectErrorNaming(SaveProject(SecondProject(), file), file, "newer");
  EXPECT_EQ(ReadBytes(file), newer);

  ExecSql(file, "UPDATE meta SET value = '0' WHERE key = 'schema_version';");
  ASSERT_TRUE(SaveProject(SecondProject(), file).ok());  // upgrading by saving again is the way
  const Result<ProjectData> back = LoadProject(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ExpectProjectsEqual(SecondProject(), *back);
}

TEST(SaveProject, RefusesDataThatWouldNotLoad) {
  ScratchDir dir;
  const auto file = dir / "bad.plumbline";
  ProjectData nan_point = MakeSyntheticProject(5, false);
  nan_point.map.points[1].position.y() = std::numeric_limits<double>::quiet_NaN();
  ExpectErrorNaming(SaveProject(nan_point, file), file, "position is not finite");

  ProjectData unknown_keyframe = MakeSyntheticProject(5, false);
  unknown_keyframe.map.points[0].observations[0].keyframe_id = 424242;
  ExpectErrorNaming(SaveProject(unknown_keyframe, file), file, "keyframe 424242");

  ProjectData duplicate_camera = MakeSyntheticProject(5, false);
  duplicate_camera.map.cameras[1].id = duplicate_camera.map.cameras[0].id;
  ExpectErrorNaming(SaveProject(duplicate_camera, file), file, "used twice");

  ProjectData bad_scale = MakeSyntheticProject(5, true);
  bad_scale.registration.cad_from_map.scale = 0;
  ExpectErrorNaming(SaveProject(bad_scale, file), file, "scale");
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(SaveProject, RegisteredWithoutCadFrameDataIsAProgrammerError) {
  ScratchDir dir;
  ProjectData project = MakeSyntheticProject(5, false);
  project.registered = true;  // but ApplyRegistration was never called
  EXPECT_THROW((void)SaveProject(project, dir / "x.plumbline"), std::logic_error);
}

TEST(SaveProject, KeepsPermissionsAndReplacesWhatALinkPointsTo) {
  ScratchDir dir;
  const auto real = dir / "real.plumbline";
  const auto link = dir / "link.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), real).ok());
  fs::permissions(real, fs::perms::owner_read | fs::perms::owner_write);
  fs::create_symlink(real.filename(), link);
  ASSERT_TRUE(SaveProject(SecondProject(), link).ok());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::status(real).permissions(), fs::perms::owner_read | fs::perms::owner_write);
  const Result<ProjectData> back = LoadProject(real);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ExpectProjectsEqual(SecondProject(), *back);
}

}  // namespace
}  // namespace plumbline
