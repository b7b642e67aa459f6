// SaveProject: the whole project into a fresh SQLite file beside the target, in one transaction,
// then renamed over the target (docs/project-format.md, "Atomic saves" and "Two writers").
//
// Why a temporary file and rename rather than rewriting the target in place inside a transaction:
// an in-place save that is killed leaves a hot journal beside the project, and until a read-write
// connection rolls it back the old content cannot be read by a read-only LoadProject; a new path
// would hold a half-built database. With rename(2) the target path only ever names a complete,
// committed file: the old one or the new one.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <random>
#include <string>
#include <system_error>

#include "plumbline/project/project.hpp"
#include "plumbline/util/utc_time.hpp"
#include "project_schema.hpp"
#include "project_write.hpp"
#include "save_steps.hpp"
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

// Who saved a file last, from its meta table (empty in files written before issue 15).
struct SaveStamp {
  std::string revision, saved_at, saved_by;
};

SaveStamp StampOf(const project_schema::OpenedProject& opened) {
  const auto get = [&](const char* key) {
    const auto it = opened.meta.find(key);
    return it == opened.meta.end() ? std::string() : it->second;
  };
  return SaveStamp{get("revision"), get("saved_at"), get("saved_by")};
}

// 128 random bits as hex: a revision no other save will repeat.
std::string NewRevision() {
  std::random_device device;
  char text[33];
  std::snprintf(text, sizeof text, "%08x%08x%08x%08x", device(), device(), device(), device());
  return text;
}

// The message of a refused save whose file another writer saved since it was loaded.
std::string ConflictMessage(const std::string& name, const SaveStamp& now) {
  std::string by = now.saved_by.empty() ? std::string("another program") : now.saved_by;
  if (!now.saved_at.empty()) by += " at " + now.saved_at;
  return name + ": not saved: the file changed since it was opened (saved by " + by +
         "); that save was kept: open the project again and redo the change";
}

// Serialises the last step of every save into one folder (flock on the folder): the check that
// the file still holds the expected revision, and the rename. Released on destruction.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder)
      : fd_(::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY)) {
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// Existing files are replaced only when they are plumbline projects this build may overwrite: a
// mistyped --out must not destroy a COLMAP database or an image, and an older build must not
// drop the tables of a newer schema. On success, who saved the file last.
Result<SaveStamp> CheckReplaceable(const fs::path& target, const std::string& name) {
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
  return StampOf(*opened);
}

// The meta rows that say which save this is (ProjectData::revision) and who made it.
bool WriteStamp(Database& db, const SaveStamp& stamp) {
  std::optional<sqlite::Statement> s = db.Prepare("INSERT INTO meta VALUES (?, ?)");
  if (!s) return false;
  const std::pair<const char*, const std::string*> rows[] = {
      {"revision", &stamp.revision}, {"saved_at", &stamp.saved_at}, {"saved_by", &stamp.saved_by}};
  for (const auto& [key, value] : rows) {
    s->Bind(1, std::string_view(key));
    s->Bind(2, *value);
    if (!s->Run()) return false;
  }
  return true;
}

// The temporary file is new and only becomes the project by the rename, so atomicity comes from
// the rename, not from SQLite's journal. The settings are SQLite's defaults, stated: a rollback
// journal (DELETE) so that a failed statement rolls back cleanly, and synchronous FULL so that
// COMMIT has fsync'ed the file before it is renamed into place (after a power cut the new name
// then holds pages that reached the disk). No WAL: it would leave -wal/-shm files beside the
// project, and the rename would separate them from it.
bool ApplySettings(Database& db) {
  return db.Exec("PRAGMA journal_mode = DELETE") && db.Exec("PRAGMA synchronous = FULL");
}

bool CreateTables(Database& db) { return db.Exec(project_schema::kTablesV7); }

// Empty on success, otherwise what failed. The transaction rolls back on every early return, and
// the caller deletes the file.
std::string WriteDatabase(const fs::path& file, const ProjectData& project, const SaveStamp& stamp,
                          const ProjectSaveOptions& options, save_steps::Counter& steps) {
  std::string why;
  std::optional<Database> db =
      Database::Open(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, why);
  if (!db) return "cannot create " + file.string() + ": " + why;
  if (!ApplySettings(*db)) return "setting up the file: " + db->Message();
  if (steps.active())
    db->SetProgressHandler(save_steps::kInstructionsPerStep, save_steps::Counter::OnProgress,
                           &steps);
  {
    sqlite::Transaction transaction(*db);
    if (!transaction.ok()) return "cannot start a transaction: " + db->Message();
    if (!CreateTables(*db)) return "creating the tables: " + db->Message();
    const int fail_after = options.fail_after_tables_for_test;
    int written = 0;
    for (const project_write::Table& table : project_write::kTables) {
      if (written == fail_after)
        return "failing on purpose after " + std::to_string(written) + " tables (test)";
      if (!table.write(*db, project))
        return std::string("writing table ") + table.name + ": " + db->Message();
      ++written;
      steps.Step();
    }
    if (written == fail_after)
      return "failing on purpose after " + std::to_string(written) + " tables (test)";
    if (!WriteStamp(*db, stamp)) return "writing table meta: " + db->Message();
    steps.Step();
    if (!transaction.Commit()) return "commit failed: " + db->Message();
    steps.Step();
  }
  db->SetProgressHandler(0, nullptr, nullptr);
  if (!db->Close()) return "closing the database failed: " + db->Message();
  steps.Step();
  return {};
}

// fsync of the folder makes the rename itself durable; best effort, as the data is already
// safely in one of the two files.
void SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Where the save goes (a link's target), and whether it replaces a file; the folder is created
// for a new file. On replacing, `last` is who saved the file last.
Result<fs::path> PrepareTarget(const fs::path& file, bool* replacing, SaveStamp* last) {
  const std::string name = file.string();
  std::error_code ec;
  fs::path target = file;
  if (fs::is_symlink(file, ec)) {
    // Replace the file the link points to, not the link.
    target = fs::weakly_canonical(file, ec);
    if (ec) return Error{name + ": cannot resolve the link: " + ec.message()};
  }
  *replacing = fs::exists(target, ec);
  if (*replacing) {
    Result<SaveStamp> stamp = CheckReplaceable(target, name);
    if (!stamp.ok()) return stamp.error();
    *last = *stamp;
  } else if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) return Error{name + ": cannot create the folder: " + ec.message()};
  }
  return target;
}

// Under the folder lock: the file still holds the revision the writer loaded (when it asked);
// then the temporary file becomes the project.
Status MoveIntoPlace(const fs::path& temp, const fs::path& target, const std::string& name,
                     const ProjectSaveOptions& options, ProjectSaveReport& report,
                     save_steps::Counter& steps) {
  FolderLock lock(target.parent_path());
  steps.Step();
  std::error_code ec;
  const bool exists = fs::exists(target, ec);
  if (options.expected_revision && exists) {
    Result<project_schema::OpenedProject> opened = project_schema::OpenProjectFile(target);
    if (!opened.ok())
      return Error{name +
                   ": not saved: the file changed since it was opened: " + opened.error().message};
    if (const SaveStamp now = StampOf(*opened); now.revision != *options.expected_revision) {
      report.conflict = true;
      return Error{ConflictMessage(name, now)};
    }
  }
  if (exists) fs::permissions(temp, fs::status(target, ec).permissions(), ec);
  steps.Step();
  fs::rename(temp, target, ec);
  if (ec) return Error{name + ": not saved, cannot move the new file into place: " + ec.message()};
  steps.Step();
  SyncFolder(target.parent_path());
  steps.Step();
  return Ok{};
}

}  // namespace

namespace project_schema {

// A save killed midway leaves "<name>.saving-<pid>" (and its journal) beside the project; the next
// save or load removes those whose process is gone. A live process with a reused pid keeps its
// file.
void RemoveStaleSaveFiles(const fs::path& project_file) {
  const std::string prefix = project_file.filename().string() + ".saving-";
  std::error_code ec;
  const fs::path folder = project_file.has_parent_path() ? project_file.parent_path() : ".";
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

}  // namespace project_schema

Status SaveProject(const ProjectData& project, const fs::path& file,
                   const ProjectSaveOptions& options, ProjectSaveReport* report_out) {
  ProjectSaveReport unused;
  ProjectSaveReport& report = report_out ? *report_out : unused;
  report.revision.clear();
  report.conflict = false;
  if (Status s = options.Check(); !s) return s;
  PLUMBLINE_CHECK(!project.registered ||
                      (project.keyframe_cam_from_cad.size() == project.map.keyframes.size() &&
                       project.point_in_cad.size() == project.map.points.size()),
                  "registered project without CAD-frame data: call ApplyRegistration first");
  const std::string name = file.string();
  if (const std::string why = project_schema::FindProblem(project); !why.empty())
    return Error{name + ": not saved: " + why};

  bool replacing = false;
  SaveStamp last;
  Result<fs::path> target = PrepareTarget(file, &replacing, &last);
  if (!target.ok()) return target.error();
  // Refused at once when the file has already moved on; checked again under the lock.
  if (replacing && options.expected_revision && last.revision != *options.expected_revision) {
    report.conflict = true;
    return Error{ConflictMessage(name, last)};
  }

  save_steps::Counter steps;
  project_schema::RemoveStaleSaveFiles(*target);
  // One temporary name per process, so that two processes saving to the same path cannot write
  // into each other's file; the folder lock orders their renames.
  TempFile temp(fs::path(target->string() + ".saving-" + std::to_string(::getpid())));
  steps.Step();
  const SaveStamp stamp{NewRevision(), UtcNowIso8601(),
                        options.writer + " (pid " + std::to_string(::getpid()) + ")"};
  if (const std::string why = WriteDatabase(temp.path(), project, stamp, options, steps);
      !why.empty())
    return Error{name +
                 (replacing ? ": not saved, the previous project is unchanged: "
                            : ": not saved, nothing was written: ") +
                 why};
  if (Status moved = MoveIntoPlace(temp.path(), *target, name, options, report, steps); !moved)
    return moved;
  temp.Keep();
  steps.Finish();
  report.revision = stamp.revision;
  return Ok{};
}

}  // namespace plumbline
