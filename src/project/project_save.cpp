// SaveProject: the whole project into a fresh SQLite file beside the target, in one transaction,
// then renamed over the target (docs/project-format.md, "Atomic saves").
//
// Why a temporary file and rename rather than rewriting the target in place inside a transaction:
// an in-place save that is killed leaves a hot journal beside the project, and until a read-write
// connection rolls it back the old content cannot be read by a read-only LoadProject; a new path
// would hold a half-built database. With rename(2) the target path only ever names a complete,
// committed file: the old one or the new one.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <string>
#include <system_error>

#include "plumbline/project/project.hpp"
#include "project_schema.hpp"
#include "project_write.hpp"
#include "sqlite_db.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;
using sqlite::Database;

// Removes a temporary database and its journal unless the save moved it into place.
class TempFile {
 public:
  explicit TempFile(fs::path path) : path_(std::move(path)) { Remove(); }
  ~TempFile() {
    if (!kept_) Remove();
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const fs::path& path() const { return path_; }
  void Keep() { kept_ = true; }

 private:
  void Remove() const {
    std::error_code ec;
    fs::remove(path_, ec);
    fs::remove(fs::path(path_.string() + "-journal"), ec);
  }
  fs::path path_;
  bool kept_ = false;
};

// Existing files are replaced only when they are plumbline projects this build may overwrite: a
// mistyped --out must not destroy a COLMAP database or an image, and an older build must not
// drop the tables of a newer schema.
Status CheckReplaceable(const fs::path& target, const std::string& name) {
  std::error_code ec;
  if (!fs::is_regular_file(target, ec))
    return Error{name + ": exists and is not a regular file; not replacing it"};
  Result<project_schema::OpenedProject> opened = project_schema::OpenProjectFile(target);
  if (!opened.ok())
    return Error{opened.error().message + "; not replacing it (remove it or choose another path)"};
  if (opened->schema_version > kProjectSchemaVersion)
    return Error{name + ": " +
                 project_schema::VersionProblem(opened->schema_version, opened->written_by) +
                 "; not replacing it"};
  return Ok{};
}

// Empty on success, otherwise what failed. The transaction rolls back on every early return, and
// the caller deletes the file.
std::string WriteDatabase(const fs::path& file, const ProjectData& project,
                          const ProjectSaveOptions& options) {
  std::string why;
  std::optional<Database> db =
      Database::Open(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, why);
  if (!db) return "cannot create " + file.string() + ": " + why;
  {
    sqlite::Transaction transaction(*db);
    if (!transaction.ok()) return "cannot start a transaction: " + db->Message();
    if (!db->Exec(project_schema::kTablesV2) || !db->Exec(project_schema::kMeasurementsTable) ||
        !db->Exec(project_schema::kRegionTable) ||
        !db->Exec(project_schema::kKeyframeChecksTable) ||
        !db->Exec(project_schema::kRegistrationDetailsTable))
      return "creating the tables: " + db->Message();
    const int fail_after = options.fail_after_tables_for_test;
    int written = 0;
    for (const project_write::Table& table : project_write::kTables) {
      if (written == fail_after)
        return "failing on purpose after " + std::to_string(written) + " tables (test)";
      if (!table.write(*db, project))
        return std::string("writing table ") + table.name + ": " + db->Message();
      ++written;
    }
    if (written == fail_after)
      return "failing on purpose after " + std::to_string(written) + " tables (test)";
    if (!transaction.Commit()) return "commit failed: " + db->Message();
  }
  if (!db->Close()) return "closing the database failed: " + db->Message();
  return {};
}

// A save killed midway leaves "<name>.saving-<pid>" (and its journal) beside the project; the next
// save removes those whose process is gone. A live process with a reused pid keeps its file.
void RemoveStaleTemporaries(const fs::path& target) {
  const std::string prefix = target.filename().string() + ".saving-";
  std::error_code ec;
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t digits = rest.find_first_not_of("0123456789");
    if (digits != std::string::npos && rest.substr(digits) != "-journal") continue;
    pid_t pid = 0;
    const char* end = rest.data() + (digits == std::string::npos ? rest.size() : digits);
    if (std::from_chars(rest.data(), end, pid).ptr != end || pid <= 0) continue;
    if (::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(e.path(), ignored);
    }
  }
}

// fsync of the folder makes the rename itself durable; best effort, as the data is already
// safely in one of the two files.
void SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

Status SaveProject(const ProjectData& project, const fs::path& file,
                   const ProjectSaveOptions& options) {
  if (Status s = options.Check(); !s) return s;
  PLUMBLINE_CHECK(!project.registered ||
                      (project.keyframe_cam_from_cad.size() == project.map.keyframes.size() &&
                       project.point_in_cad.size() == project.map.points.size()),
                  "registered project without CAD-frame data: call ApplyRegistration first");
  const std::string name = file.string();
  if (const std::string why = project_schema::FindProblem(project); !why.empty())
    return Error{name + ": not saved: " + why};

  std::error_code ec;
  fs::path target = file;
  if (fs::is_symlink(file, ec)) {
    // Replace the file the link points to, not the link.
    target = fs::weakly_canonical(file, ec);
    if (ec) return Error{name + ": cannot resolve the link: " + ec.message()};
  }
  const bool replacing = fs::exists(target, ec);
  if (replacing) {
    if (Status ok = CheckReplaceable(target, name); !ok.ok()) return ok;
  } else if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) return Error{name + ": cannot create the folder: " + ec.message()};
  }

  RemoveStaleTemporaries(target);
  // One temporary name per process, so that two processes saving to the same path cannot write
  // into each other's file; the last rename wins.
  TempFile temp(fs::path(target.string() + ".saving-" + std::to_string(::getpid())));
  if (const std::string why = WriteDatabase(temp.path(), project, options); !why.empty())
    return Error{name +
                 (replacing ? ": not saved, the previous project is unchanged: "
                            : ": not saved, nothing was written: ") +
                 why};
  if (replacing) fs::permissions(temp.path(), fs::status(target, ec).permissions(), ec);
  fs::rename(temp.path(), target, ec);
  if (ec) return Error{name + ": not saved, cannot move the new file into place: " + ec.message()};
  temp.Keep();
  SyncFolder(target.parent_path());
  return Ok{};
}

}  // namespace plumbline
