// One writer per table of schema version 7, in the order SaveProject writes them; a flight's
// tables get the rows of every flight. Private to
// src/project/.
#pragma once

#include "plumbline/project/project.hpp"
#include "sqlite_db.hpp"

namespace plumbline::project_write {

// Inserts the table's rows into `db` (inside the caller's transaction); false on an SQLite error,
// left in db.Message().
using TableWriter = bool (*)(sqlite::Database& db, const ProjectData& project);

struct Table {
  const char* name;
  TableWriter write;
};

bool WriteFlights(sqlite::Database& db, const ProjectData& project);
bool WriteCameras(sqlite::Database& db, const ProjectData& project);
bool WriteKeyframes(sqlite::Database& db, const ProjectData& project);
bool WriteMapPoints(sqlite::Database& db, const ProjectData& project);
bool WriteObservations(sqlite::Database& db, const ProjectData& project);
bool WriteRegistration(sqlite::Database& db, const ProjectData& project);
bool WritePlanes(sqlite::Database& db, const ProjectData& project);
bool WriteMeasurements(sqlite::Database& db, const ProjectData& project);
bool WriteRegion(sqlite::Database& db, const ProjectData& project);
bool WriteKeyframeChecks(sqlite::Database& db, const ProjectData& project);
bool WriteMeta(sqlite::Database& db, const ProjectData& project);

// meta goes last: should the pages of an unfinished transaction ever reach a file without their
// journal, that file has no meta rows and LoadProject refuses it as "not a plumbline project".
inline constexpr Table kTables[] = {
    {"flights", WriteFlights},
    {"cameras", WriteCameras},
    {"keyframes", WriteKeyframes},
    {"map_points", WriteMapPoints},
    {"observations", WriteObservations},
    {"registration", WriteRegistration},
    {"planes", WritePlanes},
    {"measurements", WriteMeasurements},
    {"region", WriteRegion},
    {"keyframe_checks", WriteKeyframeChecks},
    {"meta", WriteMeta},
};

}  // namespace plumbline::project_write
