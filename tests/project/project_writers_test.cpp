// Two writers on one project file (issue 15, docs/project-format.md "Two writers"): every save has
// a revision; a save back to the file it was loaded from is refused when another writer saved
// meanwhile, or merges its change onto that writer's version; nothing is silently dropped, also
// with several processes saving at once. And stale temporary files of killed saves are removed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using test::MakeSyntheticProject;
using test::ScratchDir;

ProjectMeasurement Measurement(std::int64_t id, double distance_m, const std::string& created) {
  ProjectMeasurement m;
  m.id = id;
  m.keyframe_id = 3;  // a keyframe of MakeSyntheticProject
  m.from_px = {100 + id, 200};
  m.to_px = {300, 400 + distance_m};
  m.distance_m = distance_m;
  m.sigma_m = 0.002;
  m.method = "plane";
  m.created = created;
  return m;
}

Result<ProjectData> SavedAndLoaded(const ProjectData& p, const fs::path& file) {
  if (Status s = SaveProject(p, file); !s.ok()) return s.error();
  return LoadProject(file);
}

std::vector<double> Distances(const ProjectData& p) {
  std::vector<double> d;
  for (const ProjectMeasurement& m : p.measurements) d.push_back(m.distance_m);
  return d;
}

TEST(ProjectWriters, EverySaveHasANewRevisionThatLoadReads) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  ProjectSaveReport first, second;
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file, {}, &first).ok());
  const Result<ProjectData> loaded = LoadProject(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->revision, first.revision);
  EXPECT_EQ(first.revision.size(), 32u);
  ASSERT_TRUE(SaveProject(*loaded, file, {.expected_revision = loaded->revision}, &second).ok());
  EXPECT_NE(second.revision, first.revision);
  EXPECT_EQ(LoadProject(file)->revision, second.revision);
}

TEST(ProjectWriters, ASecondWriterIsRefusedAndTheFirstOnesSaveKept) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  Result<ProjectData> window = SavedAndLoaded(MakeSyntheticProject(), file);
  ASSERT_TRUE(window.ok());
  ProjectData cli = *window;  // both loaded the same revision
  cli.planes.clear();
  cli.point_plane.clear();
  ASSERT_TRUE(
      SaveProject(cli, file, {.expected_revision = cli.revision, .writer = "plumbline planes"})
          .ok());
  window->measurements.push_back(Measurement(77, 1.5, "2026-12-22T10:00:00Z"));
  ProjectSaveReport report;
  const Status refused =
      SaveProject(*window, file, {.expected_revision = window->revision}, &report);
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(report.conflict);
  const std::string& m = refused.error().message;
  EXPECT_NE(m.find(file.string()), std::string::npos) << m;
  EXPECT_NE(m.find("changed since it was opened"), std::string::npos) << m;
  EXPECT_NE(m.find("plumbline planes (pid " + std::to_string(::getpid()) + ") at 20"),
            std::string::npos)
      << m;
  const Result<ProjectData> now = LoadProject(file);
  ASSERT_TRUE(now.ok());
  EXPECT_TRUE(now->planes.empty());  // the other writer's save is what the file holds
  EXPECT_EQ(now->measurements.size(), window->measurements.size() - 1);
}

TEST(ProjectWriters, WithoutAnExpectedRevisionASaveReplacesTheFile) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  ProjectData fresh = MakeSyntheticProject(12, /*registered=*/false);  // `new --out` over it
  ASSERT_TRUE(SaveProject(fresh, file).ok());
  EXPECT_EQ(LoadProject(file)->map.points.size(), fresh.map.points.size());
}

TEST(ProjectWriters, TheWindowsEditsMergeOntoAnotherWritersVersion) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  ProjectData start = MakeSyntheticProject();  // measurements 40 and 9
  start.region = {"Wall_A", "Wall_B"};
  Result<ProjectData> base = SavedAndLoaded(start, file);
  ASSERT_TRUE(base.ok());
  ASSERT_EQ(base->measurements.size(), 2u);

  // Another window adds a measurement with the id this window will also pick, and a region
  // element, and saves first.
  ProjectData other = *base;
  other.measurements.push_back(Measurement(41, 2.25, "2026-12-22T10:00:00Z"));
  other.region.push_back("Wall_C");
  ASSERT_TRUE(SaveProjectMerging(other, file, nullptr).ok());

  // This window deleted measurement 40, added its own 41, and took Wall_A out of the region.
  ProjectData mine = *base;
  mine.measurements.erase(mine.measurements.begin());
  mine.measurements.push_back(Measurement(41, 3.5, "2026-12-22T10:00:05Z"));
  mine.region = {"Wall_B"};
  const ProjectChange redo = [&](ProjectData& on_disk) -> Status {
    MergeWorkstationEdits(on_disk, base->measurements, mine.measurements, base->region,
                          mine.region);
    return Ok{};
  };
  ProjectSaveReport report;
  const Status saved = SaveProjectMerging(mine, file, redo, {}, &report);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(report.merges, 1);

  const Result<ProjectData> now = LoadProject(file);
  ASSERT_TRUE(now.ok()) << now.error().message;
  // 9 (kept by both), the other's 41 (2.25 m), this window's (3.5 m) renumbered 42; 40 deleted.
  ASSERT_EQ(Distances(*now), (std::vector<double>{base->measurements[1].distance_m, 2.25, 3.5}));
  EXPECT_EQ(now->measurements[1].id, 41);
  EXPECT_EQ(now->measurements[2].id, 42);
  EXPECT_EQ(now->region, (std::vector<std::string>{"Wall_B", "Wall_C"}));
  // Merging again (a window that has not reopened yet) adds nothing twice.
  ProjectData again = *now;
  MergeWorkstationEdits(again, base->measurements, mine.measurements, base->region, mine.region);
  EXPECT_EQ(Distances(again), Distances(*now));
}

TEST(ProjectWriters, AChangeThatNoLongerAppliesIsRefusedWithItsReason) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  Result<ProjectData> base = SavedAndLoaded(MakeSyntheticProject(), file);
  ASSERT_TRUE(base.ok());
  ProjectData other = MakeSyntheticProject(30);  // another map (as after a new registration)
  other.revision = base->revision;
  ASSERT_TRUE(SaveProjectMerging(other, file, nullptr).ok());
  const ProjectData planes_fitted = *base;
  const ProjectChange put_planes = [&](ProjectData& on_disk) -> Status {
    if (!SameAlignedMap(on_disk, planes_fitted)) return Error{"not the map the planes fit"};
    return Ok{};
  };
  const Status refused = SaveProjectMerging(planes_fitted, file, put_planes);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("not the map the planes fit"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(LoadProject(file)->map.points.size(), 30u);
}

TEST(ProjectWriters, SameAlignedMapComparesKeyframesAndPoints) {
  const ProjectData a = MakeSyntheticProject();
  ProjectData b = a;
  b.measurements.clear();
  b.planes.clear();
  EXPECT_TRUE(SameAlignedMap(a, b));
  b.point_in_cad[3].x() += 1e-9;
  EXPECT_FALSE(SameAlignedMap(a, b));
  EXPECT_FALSE(SameAlignedMap(a, MakeSyntheticProject(41)));
}

// Eight processes load the same revision, each adds one measurement and saves with the window's
// merge: the file ends with all eight (the folder lock orders the check-and-rename of each save).
TEST(ProjectWriters, EightProcessesSavingAtOnceLoseNothing) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  ProjectData start = MakeSyntheticProject();
  start.measurements.clear();
  Result<ProjectData> base = SavedAndLoaded(start, file);
  ASSERT_TRUE(base.ok());
  constexpr int kWriters = 8;
  std::vector<pid_t> children;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ProjectData mine = *base;
      mine.measurements.push_back(
          Measurement(1, 1.0 + w, "2026-12-22T10:00:0" + std::to_string(w)));
      const ProjectChange redo = [&](ProjectData& on_disk) -> Status {
        MergeWorkstationEdits(on_disk, base->measurements, mine.measurements, {}, {});
        return Ok{};
      };
      ProjectSaveOptions options;
      // Up to 3 merges per writer are allowed before giving up: with 8 at once a writer may meet
      // more conflicts, so each retries as the window would (Save again).
      for (int attempt = 0; attempt < 10; ++attempt) {
        Result<ProjectData> latest = LoadProject(file);
        if (!latest.ok()) ::_exit(2);
        ProjectData on_latest = *latest;
        if (Status s = redo(on_latest); !s.ok()) ::_exit(3);
        if (SaveProjectMerging(on_latest, file, redo, options).ok()) ::_exit(0);
      }
      ::_exit(1);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "writer exit " << status;
  }
  const Result<ProjectData> now = LoadProject(file);
  ASSERT_TRUE(now.ok()) << now.error().message;
  std::vector<double> d = Distances(*now);
  std::sort(d.begin(), d.end());
  EXPECT_EQ(d, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"site.plumbline"});
}

// Without the revision check (a writer that does not merge but only replaces), the same race
// would lose updates; with it, a plain save of stale data is refused.
TEST(ProjectWriters, AStaleSaveIsRefusedEvenWhenItsWriteFinishesLast) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  Result<ProjectData> base = SavedAndLoaded(MakeSyntheticProject(), file);
  ASSERT_TRUE(base.ok());
  ProjectData newer = *base;
  newer.measurements.push_back(Measurement(90, 4.0, "2026-12-22T11:00:00Z"));
  ASSERT_TRUE(SaveProject(newer, file, {.expected_revision = newer.revision}).ok());
  const Status stale = SaveProject(*base, file, {.expected_revision = base->revision});
  EXPECT_FALSE(stale.ok());
  EXPECT_EQ(LoadProject(file)->measurements.size(), newer.measurements.size());
}

void Touch(const fs::path& path) { std::ofstream(path) << "half a database"; }

TEST(ProjectWriters, LoadAndSaveRemoveTheTemporaryFilesOfKilledSaves) {
  ScratchDir dir;
  const fs::path file = dir / "site.plumbline";
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);  // a process that is gone
  const std::string killed = file.string() + ".saving-" + std::to_string(dead);
  const std::string alive = file.string() + ".saving-" + std::to_string(::getpid());
  Touch(killed);
  Touch(killed + "-journal");
  Touch(alive);                              // a save still running in a live process
  Touch(dir / "other.plumbline.saving-1x");  // not ours
  ASSERT_TRUE(LoadProject(file).ok());
  EXPECT_EQ(dir.Entries(),
            (std::vector<std::string>{"other.plumbline.saving-1x", "site.plumbline",
                                      "site.plumbline.saving-" + std::to_string(::getpid())}));
  Touch(killed);
  ASSERT_TRUE(SaveProject(MakeSyntheticProject(), file).ok());
  // The save's own temporary name is this process's: it replaced it, and left nothing.
  EXPECT_EQ(dir.Entries(),
            (std::vector<std::string>{"other.plumbline.saving-1x", "site.plumbline"}));
}

}  // namespace
}  // namespace plumbline
