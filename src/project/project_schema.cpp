#include "project_schema.hpp"

#include <charconv>
#include <cstdint>
#include <optional>
#include <system_error>

namespace plumbline::project_schema {

// Column order and meaning: docs/project-format.md, which also gives the layouts of versions 1-6
// (read by project_load.cpp). REFERENCES clauses document the links; SQLite does not enforce them
// (foreign_keys is off), FindProblem does, with messages that name the row.
// Version 7 (issue 17): several flights. Every table of a flight's data has a flight column
// (-> flights.id), last, and its keys are the old keys within a flight; the tables are stored in
// key order (WITHOUT ROWID), so that one flight's rows are one range, read without an index
// lookup per row. registration and registration_details have one row per registered flight.
const char* const kTablesV7 = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);
CREATE TABLE flights (
  id         INTEGER PRIMARY KEY,
  date       TEXT NOT NULL,
  images_dir TEXT NOT NULL,
  map_source TEXT NOT NULL
);
CREATE TABLE cameras (
  id      INTEGER NOT NULL,
  ordinal INTEGER NOT NULL,
  width   INTEGER NOT NULL,
  height  INTEGER NOT NULL,
  fx REAL NOT NULL, fy REAL NOT NULL, cx REAL NOT NULL, cy REAL NOT NULL,
  k1 REAL NOT NULL, k2 REAL NOT NULL, p1 REAL NOT NULL, p2 REAL NOT NULL, k3 REAL NOT NULL,
  flight  INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, id), UNIQUE (flight, ordinal)
) WITHOUT ROWID;
CREATE TABLE keyframes (
  id        INTEGER NOT NULL,
  ordinal   INTEGER NOT NULL,
  image     TEXT NOT NULL,
  timestamp REAL NOT NULL,
  camera_id INTEGER NOT NULL,
  cam_from_map_qw REAL NOT NULL, cam_from_map_qx REAL NOT NULL,
  cam_from_map_qy REAL NOT NULL, cam_from_map_qz REAL NOT NULL,
  cam_from_map_tx REAL NOT NULL, cam_from_map_ty REAL NOT NULL, cam_from_map_tz REAL NOT NULL,
  cam_from_cad_qw REAL, cam_from_cad_qx REAL, cam_from_cad_qy REAL, cam_from_cad_qz REAL,
  cam_from_cad_tx REAL, cam_from_cad_ty REAL, cam_from_cad_tz REAL,
  flight    INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, id), UNIQUE (flight, ordinal)
) WITHOUT ROWID;
CREATE TABLE map_points (
  id      INTEGER NOT NULL,
  ordinal INTEGER NOT NULL,
  map_x REAL NOT NULL, map_y REAL NOT NULL, map_z REAL NOT NULL,
  cad_x REAL, cad_y REAL, cad_z REAL,
  reference_keyframe INTEGER,
  r INTEGER NOT NULL, g INTEGER NOT NULL, b INTEGER NOT NULL,
  plane INTEGER,
  flight  INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, id), UNIQUE (flight, ordinal)
) WITHOUT ROWID;
CREATE TABLE observations (
  point_id    INTEGER NOT NULL,
  ordinal     INTEGER NOT NULL,
  keyframe_id INTEGER NOT NULL,
  u REAL NOT NULL,
  v REAL NOT NULL,
  flight      INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, point_id, ordinal)
) WITHOUT ROWID;
CREATE TABLE registration (
  id     INTEGER PRIMARY KEY REFERENCES flights(id),
  method TEXT NOT NULL,
  scale  REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  tx REAL NOT NULL, ty REAL NOT NULL, tz REAL NOT NULL,
  report_json TEXT NOT NULL
);
CREATE TABLE registration_details (
  id                  INTEGER PRIMARY KEY REFERENCES registration(id),
  scale_sigma_rel     REAL NOT NULL,
  rotation_sigma_deg  REAL NOT NULL,
  translation_sigma_m REAL NOT NULL,
  keyframe0           INTEGER NOT NULL,
  keyframe1           INTEGER NOT NULL
);
CREATE TABLE planes (
  id INTEGER NOT NULL,
  nx REAL NOT NULL, ny REAL NOT NULL, nz REAL NOT NULL,
  offset REAL NOT NULL,
  min_x REAL NOT NULL, min_y REAL NOT NULL, min_z REAL NOT NULL,
  max_x REAL NOT NULL, max_y REAL NOT NULL, max_z REAL NOT NULL,
  rms_m REAL NOT NULL,
  inlier_count INTEGER NOT NULL,
  flight INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, id)
) WITHOUT ROWID;
CREATE TABLE measurements (
  id          INTEGER NOT NULL,
  ordinal     INTEGER NOT NULL,
  keyframe_id INTEGER NOT NULL,
  from_u REAL NOT NULL, from_v REAL NOT NULL,
  to_u   REAL NOT NULL, to_v   REAL NOT NULL,
  distance_m REAL NOT NULL,
  sigma_m    REAL NOT NULL,
  method     TEXT NOT NULL,
  element    TEXT NOT NULL,
  created    TEXT NOT NULL,
  flight      INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, id), UNIQUE (flight, ordinal)
) WITHOUT ROWID;
CREATE TABLE region (
  ordinal INTEGER PRIMARY KEY,
  element TEXT NOT NULL UNIQUE
);
CREATE TABLE keyframe_checks (
  keyframe_id      INTEGER NOT NULL,
  ordinal          INTEGER NOT NULL,
  state            TEXT NOT NULL,
  windows_expected INTEGER NOT NULL,
  windows_agreeing INTEGER NOT NULL,
  points           INTEGER NOT NULL,
  points_on_model  INTEGER NOT NULL,
  reason           TEXT NOT NULL,
  flight           INTEGER NOT NULL REFERENCES flights(id),
  PRIMARY KEY (flight, keyframe_id), UNIQUE (flight, ordinal)
) WITHOUT ROWID;
)sql";

const char* const kIndexes =
    "CREATE INDEX observations_by_keyframe ON observations (flight, keyframe_id);";

std::string DescribeFailure(const sqlite::Database& db) {
  if (db.ExtendedCode() == SQLITE_READONLY_ROLLBACK)
    // plumbline's own saves never leave a journal at a project path (they rename a committed
    // file into place); another program writing the file in place can.
    return "a write to it was interrupted and left a hot journal beside it; a read-only load "
           "cannot roll that back: open it once with the sqlite3 shell, then load again";
  switch (db.ExtendedCode() & 0xff) {
    case SQLITE_NOTADB:
      return "not a SQLite database, so not a plumbline project";
    case SQLITE_CORRUPT:
      return "damaged SQLite database (truncated or corrupt): " + db.Message();
    case SQLITE_CANTOPEN:
      return "cannot open: " + db.Message();
    default:
      return db.Message();
  }
}

Result<OpenedProject> OpenProjectFile(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return Error{name + ": file not found"};
  if (std::filesystem::is_directory(file, ec))
    return Error{name + ": is a folder, expected a project file"};

  std::string why;
  // NOMUTEX: a connection is used by one thread at a time here, and SQLite's per-call mutex was
  // a tenth of reading a 1M-point project.
  std::optional<sqlite::Database> db =
      sqlite::Database::Open(file, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, why);
  if (!db) return Error{name + ": cannot open: " + why};
  // The first query reads the header and schema: a text file, a truncated or damaged file fail
  // here.
  std::optional<sqlite::Statement> has_meta =
      db->Prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
  if (!has_meta) return Error{name + ": " + DescribeFailure(*db)};
  const int rc = has_meta->Step();
  if (rc != SQLITE_ROW) return Error{name + ": " + DescribeFailure(*db)};
  if (has_meta->Int(0) == 0)
    return Error{name + ": a SQLite database but not a plumbline project (no meta table)"};
  has_meta.reset();
  // SQLite zero-fills a short last page, so a file cut inside its last page reads as if whole;
  // the page count in the header says how long the file must be.
  std::optional<sqlite::Statement> size =
      db->Prepare("SELECT page_count * page_size FROM pragma_page_count(), pragma_page_size()");
  if (!size || size->Step() != SQLITE_ROW) return Error{name + ": " + DescribeFailure(*db)};
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  if (!ec && bytes < static_cast<std::uintmax_t>(size->Int(0)))
    return Error{name + ": truncated: " + std::to_string(bytes) + " bytes, its header says " +
                 std::to_string(size->Int(0)) + " (an interrupted copy?)"};
  size.reset();

  OpenedProject opened{std::move(*db), {}, 0, "unknown"};
  std::optional<sqlite::Statement> rows = opened.db.Prepare("SELECT key, value FROM meta");
  if (!rows) return Error{name + ": meta table: " + DescribeFailure(opened.db)};
  int step = SQLITE_ROW;
  while ((step = rows->Step()) == SQLITE_ROW) {
    if (rows->Type(0) != SQLITE_TEXT || rows->Type(1) != SQLITE_TEXT)
      return Error{name + ": meta table: a key or value is not text"};
    opened.meta[rows->Text(0)] = rows->Text(1);
  }
  if (step != SQLITE_DONE) return Error{name + ": meta table: " + DescribeFailure(opened.db)};

  const auto format = opened.meta.find("format");
  if (format == opened.meta.end() || format->second != kFormat)
    return Error{name + ": a SQLite database but not a plumbline project (meta.format is " +
                 (format == opened.meta.end() ? "missing" : "'" + format->second + "'") + ")"};
  if (const auto by = opened.meta.find("written_by"); by != opened.meta.end())
    opened.written_by = by->second;
  const auto version = opened.meta.find("schema_version");
  if (version == opened.meta.end())
    return Error{name + ": plumbline project without meta.schema_version"};
  const std::string& v = version->second;
  const auto [end, err] = std::from_chars(v.data(), v.data() + v.size(), opened.schema_version);
  if (err != std::errc() || end != v.data() + v.size())
    return Error{name + ": meta.schema_version '" + v + "' is not an integer"};
  return opened;
}

namespace {

std::string Range() {
  if (kOldestReadableProjectSchema == kProjectSchemaVersion)
    return std::to_string(kProjectSchemaVersion);
  return std::to_string(kOldestReadableProjectSchema) + " to " +
         std::to_string(kProjectSchemaVersion);
}

}  // namespace

std::string VersionProblem(int version, const std::string& written_by) {
  const std::string found =
      "project schema version " + std::to_string(version) + " (written by " + written_by + ")";
  if (version > kProjectSchemaVersion)
    return found + " is newer than this build reads (" + std::to_string(kProjectSchemaVersion) +
           "): update plumbline to open it";
  if (version < kOldestReadableProjectSchema)
    return found + " is older than this build reads (" + Range() +
           "): open it with the plumbline version that wrote it, or re-create the project with "
           "`plumbline register`";
  return {};
}

}  // namespace plumbline::project_schema
