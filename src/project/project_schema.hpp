// The project schema (docs/project-format.md) and what SaveProject and LoadProject share: the DDL,
// the meta keys, opening a file as a project, and the checks every saved or loaded project passes.
// Private to src/project/.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "plumbline/project/project.hpp"
#include "sqlite_db.hpp"

namespace plumbline::project_schema {

// meta.format of every plumbline project.
inline constexpr const char* kFormat = "plumbline-project";

// Schema version 7, the one every save writes (several flights): every table, created inside the
// save's transaction. The index on observations(flight, keyframe_id) is created after the rows are
// in (kIndexes): building it once from sorted keys is several times faster than maintaining it
// through 500k inserts. Older versions (docs/project-format.md) are read, never written.
extern const char* const kTablesV7;
extern const char* const kIndexes;

// A file opened read-only whose meta table says it is a plumbline project. schema_version is
// what the file says, not yet checked against this build (see VersionProblem).
struct OpenedProject {
  sqlite::Database db;
  std::map<std::string, std::string> meta;
  int schema_version = 0;
  std::string written_by;  // meta.written_by, "unknown" when absent
};

// Opens `file` with SQLITE_OPEN_READONLY (never creates or changes it) and reads its meta table.
// Errors name the file: missing, a folder, not a SQLite database, damaged, a SQLite database
// without plumbline's meta table or format, an unreadable schema_version.
Result<OpenedProject> OpenProjectFile(const std::filesystem::path& file);

// A save killed midway leaves "<name>.saving-<pid>" (and its journal) beside the project: removes
// those of `project_file` whose process is gone (SaveProject and LoadProject call it).
void RemoveStaleSaveFiles(const std::filesystem::path& project_file);

// Empty when this build reads `version`; otherwise why not and what to do, for a message that
// starts with the file name.
std::string VersionProblem(int version, const std::string& written_by);

// SQLite's last error on `db`, in words a user can act on (not a database, damaged, ...).
std::string DescribeFailure(const sqlite::Database& db);

// Empty when `project` is consistent; otherwise the first problem: duplicate ids, a reference to
// a camera/keyframe that is not there, a value that is not finite, a camera that fails
// Camera::Validate, CAD-frame data that is not index-aligned with the map when registered;
// planes in an unregistered project, a plane with a non-finite value or a normal that is not
// unit, a point-plane assignment that is not one per point, names a missing plane, or disagrees
// with a plane's inlier_count; a measurement with a duplicate id, a missing keyframe, a
// non-finite value or a negative distance or sigma; a region entry that is empty or listed twice.
// SaveProject refuses what LoadProject would refuse, so that every saved file loads.
std::string FindProblem(const ProjectData& project);

}  // namespace plumbline::project_schema
