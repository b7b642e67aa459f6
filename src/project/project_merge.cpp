// SaveProjectMerging: a save back to the file a project was loaded from that keeps what another
// writer saved in between (docs/project-format.md, "Two writers").
#include <algorithm>

#include "plumbline/project/project.hpp"

namespace plumbline {

namespace {

constexpr int kMaxMerges = 3;

// One measurement is the same as another when every field but the id is: two windows may both
// number their first new measurement 7, and a merged one may have been given another id.
bool SameMeasurement(const ProjectMeasurement& a, const ProjectMeasurement& b) {
  return a.keyframe_id == b.keyframe_id && a.from_px == b.from_px && a.to_px == b.to_px &&
         a.distance_m == b.distance_m && a.sigma_m == b.sigma_m && a.method == b.method &&
         a.element == b.element && a.created == b.created;
}

template <class T, class Same>
bool Contains(const std::vector<T>& list, const T& item, Same same) {
  return std::any_of(list.begin(), list.end(), [&](const T& x) { return same(x, item); });
}

void MergeMeasurements(std::vector<ProjectMeasurement>& on_disk,
                       const std::vector<ProjectMeasurement>& base,
                       const std::vector<ProjectMeasurement>& mine) {
  std::erase_if(on_disk, [&](const ProjectMeasurement& m) {
    return Contains(base, m, SameMeasurement) && !Contains(mine, m, SameMeasurement);
  });
  std::int64_t next_id = 1;
  for (const ProjectMeasurement& m : on_disk) next_id = std::max(next_id, m.id + 1);
  for (const ProjectMeasurement& m : mine) {
    if (Contains(base, m, SameMeasurement) || Contains(on_disk, m, SameMeasurement)) continue;
    ProjectMeasurement added = m;
    const bool id_taken = std::any_of(on_disk.begin(), on_disk.end(),
                                      [&](const ProjectMeasurement& d) { return d.id == m.id; });
    if (id_taken) added.id = next_id;
    next_id = std::max(next_id, added.id + 1);
    on_disk.push_back(added);
  }
}

void MergeRegion(std::vector<std::string>& on_disk, const std::vector<std::string>& base,
                 const std::vector<std::string>& mine) {
  const auto same = [](const std::string& a, const std::string& b) { return a == b; };
  std::erase_if(on_disk, [&](const std::string& name) {
    return Contains(base, name, same) && !Contains(mine, name, same);
  });
  for (const std::string& name : mine)
    if (!Contains(base, name, same) && !Contains(on_disk, name, same)) on_disk.push_back(name);
}

}  // namespace

void MergeWorkstationEdits(ProjectData& on_disk, const std::vector<ProjectMeasurement>& base,
                           const std::vector<ProjectMeasurement>& mine,
                           const std::vector<std::string>& base_region,
                           const std::vector<std::string>& my_region) {
  MergeMeasurements(on_disk.measurements, base, mine);
  MergeRegion(on_disk.region, base_region, my_region);
}

Status SaveProjectMerging(const ProjectData& project, const std::filesystem::path& file,
                          const ProjectChange& reapply, ProjectSaveOptions options,
                          ProjectSaveReport* report_out) {
  ProjectSaveReport unused;
  ProjectSaveReport& report = report_out ? *report_out : unused;
  report.merges = 0;
  options.expected_revision = project.revision;
  Status saved = SaveProject(project, file, options, &report);
  // Each round loads what the other writer left and redoes this writer's change on it; a writer
  // that keeps saving in between could starve this one, hence the limit.
  for (int round = 0; !saved.ok() && report.conflict && reapply && round < kMaxMerges; ++round) {
    Result<ProjectData> on_disk = LoadProject(file);
    if (!on_disk.ok())
      return Error{file.string() +
                   ": not saved: another program changed it and it cannot be read "
                   "back: " +
                   on_disk.error().message};
    // The edits are of this writer's flight, whichever the other writer had chosen.
    if (Status same = SelectFlight(*on_disk, std::to_string(project.flight_id)); !same.ok())
      return Error{file.string() + ": not saved: another program changed it and its flight " +
                   std::to_string(project.flight_id) + " is gone: " + same.error().message};
    if (Status redone = reapply(*on_disk); !redone.ok())
      return Error{file.string() + ": not saved: another program changed it since it was opened, " +
                   "and this change does not apply to its version: " + redone.error().message};
    options.expected_revision = on_disk->revision;
    ++report.merges;
    saved = SaveProject(*on_disk, file, options, &report);
  }
  return saved;
}

}  // namespace plumbline
