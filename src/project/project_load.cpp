// LoadProject: opens read-only, checks the format and schema version, reads every table of that
// version (1: no planes; 2: planes and map_points.plane; 3: measurements; 4: the region; 5: the
// keyframe checks; 6: the registration details) with typed, NULL-checked columns, then
// runs the same consistency rules as the save.
#include <algorithm>
#include <cmath>
#include <future>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "plumbline/project/project.hpp"
#include "project_schema.hpp"
#include "sqlite_db.hpp"

namespace plumbline {
namespace {

using sqlite::Database;
using sqlite::Statement;

// Typed access to the current row of a SELECT; the first bad column (NULL where a value is
// required, a text where a number is) is kept as the problem, naming table, row and column.
class Row {
 public:
  Row(const Statement& s, const char* table) : s_(s), table_(table) {}
  void Next() { ++row_; }
  const std::string& problem() const { return problem_; }
  void Fail(const std::string& why) {
    if (problem_.empty()) problem_ = table_ + " row " + std::to_string(row_) + ": " + why;
  }

  bool IsNull(int c) const { return sqlite3_value_type(s_.Value(c)) == SQLITE_NULL; }
  double Real(int c, const char* column) {
    sqlite3_value* v = s_.Value(c);
    const int t = sqlite3_value_type(v);
    if (t == SQLITE_FLOAT || t == SQLITE_INTEGER) return sqlite3_value_double(v);
    Wrong(column, t, "a number");
    return 0.0;
  }
  std::int64_t Int(int c, const char* column) {
    sqlite3_value* v = s_.Value(c);
    const int t = sqlite3_value_type(v);
    if (t == SQLITE_INTEGER) return sqlite3_value_int64(v);
    Wrong(column, t, "an integer");
    return 0;
  }
  int SmallInt(int c, const char* column, std::int64_t lo, std::int64_t hi) {
    const std::int64_t v = Int(c, column);
    if (v < lo || v > hi)
      Fail(std::string(column) + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
    return static_cast<int>(v);
  }
  std::string Text(int c, const char* column) {
    const int t = s_.Type(c);
    if (t == SQLITE_TEXT) return s_.Text(c);
    Wrong(column, t, "text");
    return {};
  }
  // Seven columns qw qx qy qz tx ty tz. The quaternion is kept bit for bit when it is unit to
  // 1e-6 (as saved), renormalised when edited by hand, refused when zero or not finite.
  Rigid3d Pose(int first, const char* name) {
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = Real(first + i, name);
    Rigid3d pose;
    pose.rotation = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
    pose.translation = {v[4], v[5], v[6]};
    const double norm = pose.rotation.norm();
    if (!std::isfinite(norm) || norm < 1e-12) {
      Fail(std::string(name) + ": rotation is not a quaternion");
    } else if (std::abs(norm - 1.0) > 1e-6) {
      pose.rotation.normalize();
    }
    return pose;
  }
  Eigen::Vector3d Point(int first, const char* name) {
    return {Real(first, name), Real(first + 1, name), Real(first + 2, name)};
  }
  // True when all `count` columns from `first` are NULL; a partly NULL group is a problem.
  bool AllNull(int first, int count, const char* name) {
    int nulls = 0;
    for (int i = 0; i < count; ++i) nulls += IsNull(first + i);
    if (nulls != 0 && nulls != count) Fail(std::string(name) + " is partly NULL");
    return nulls == count;
  }

 private:
  void Wrong(const char* column, int type, const char* expected) {
    Fail(std::string("column ") + column + " is " +
         (type == SQLITE_NULL ? "NULL" : "of type " + std::to_string(type)) + ", expected " +
         expected);
  }
  const Statement& s_;
  std::string table_;
  std::int64_t row_ = 1;
  std::string problem_;
};

// Runs `sql` and calls read(row) for each result row; the problem, if any, names the
// table. Prepare failures (a missing table or column) are reported with SQLite's words.
template <class ReadRow>
std::string ForEachRow(Database& db, const char* table, const char* sql, ReadRow read) {
  std::optional<Statement> s = db.Prepare(sql);
  if (!s) return std::string("table ") + table + ": " + project_schema::DescribeFailure(db);
  Row row(*s, table);
  int rc = SQLITE_ROW;
  while ((rc = s->Step()) == SQLITE_ROW) {
    read(row);
    if (!row.problem().empty()) return row.problem();
    row.Next();
  }
  if (rc != SQLITE_DONE)
    return std::string("table ") + table + ": " + project_schema::DescribeFailure(db);
  return {};
}

// "flight 2 (2025-03-14)", for messages.
std::string FlightName(const ProjectFlight& f) {
  return "flight " + std::to_string(f.flight_id) + (f.date.empty() ? "" : " (" + f.date + ")");
}

// Which flight's rows a reader reads: every row of an older file (one flight), the rows of one
// flight of a version 7 file.
struct Scope {
  int version = kProjectSchemaVersion;
  std::int64_t flight_id = 1;
  // The WHERE clause that keeps this flight's rows, on `column` (empty before version 7).
  std::string Where(const char* column = "flight") const {
    if (version < 7) return {};
    return std::string(" WHERE ") + column + " = " + std::to_string(flight_id);
  }
};

// map_points.plane of the point at `index`: NULL in every row (no assignment) or set in every row
// (-1 = outlier, else a planes.id); whether a plane id exists is FindProblem's to check.
void ReadPointPlane(Row& r, int c, std::size_t index, std::vector<int>& point_plane) {
  if (r.IsNull(c)) {
    if (!point_plane.empty()) r.Fail("plane is NULL, but earlier points have one (all or none)");
    return;
  }
  if (point_plane.size() != index)
    return r.Fail("plane is set, but earlier points have NULL (all or none)");
  point_plane.push_back(r.SmallInt(c, "plane", INT32_MIN, INT32_MAX));
}

// Version 6 keeps the registration's uncertainty and keyframes in registration_details; older
// files had them only inside report_json, which is read for them here, once, on load.
std::string ReadRegistrationDetails(Database& db, const Scope& scope, ProjectFlight& p) {
  if (!p.registered) return {};
  RegistrationRecord& reg = p.registration;
  if (scope.version < 6) {
    const nlohmann::json j = nlohmann::json::parse(reg.report_json, nullptr, false);
    if (!j.is_object()) return {};
    if (const auto u = j.find("uncertainty"); u != j.end() && u->is_object()) {
      reg.scale_sigma_rel = u->value("scale_sigma_rel", 0.0);
      reg.rotation_sigma_deg = u->value("rotation_sigma_deg", 0.0);
      reg.translation_sigma_m = u->value("translation_sigma_m", 0.0);
    }
    if (const auto k = j.find("keyframes"); k != j.end() && k->is_array() && k->size() == 2 &&
                                            (*k)[0].is_number_integer() &&
                                            (*k)[1].is_number_integer()) {
      reg.keyframe0 = (*k)[0].get<std::int64_t>();
      reg.keyframe1 = (*k)[1].get<std::int64_t>();
    }
    return {};
  }
  int rows = 0;
  std::string why = ForEachRow(
      db, "registration_details",
      ("SELECT scale_sigma_rel, rotation_sigma_deg, translation_sigma_m, keyframe0, keyframe1 "
       "FROM registration_details" +
       scope.Where("id"))
          .c_str(),
      [&](Row& r) {
        ++rows;
        reg.scale_sigma_rel = r.Real(0, "scale_sigma_rel");
        reg.rotation_sigma_deg = r.Real(1, "rotation_sigma_deg");
        reg.translation_sigma_m = r.Real(2, "translation_sigma_m");
        reg.keyframe0 = r.Int(3, "keyframe0");
        reg.keyframe1 = r.Int(4, "keyframe1");
      });
  if (why.empty() && rows != 1)
    why = "table registration_details: " + std::to_string(rows) + " rows for one registration";
  return why;
}

// The registration table: at most one row.
std::string ReadRegistration(Database& db, const Scope& scope, ProjectFlight& p) {
  return ForEachRow(
      db, "registration",
      ("SELECT method, scale, qw, qx, qy, qz, tx, ty, tz, report_json FROM registration" +
       scope.Where("id"))
          .c_str(),
      [&](Row& r) {
        if (p.registered) return r.Fail("more than one registration");
        p.registered = true;
        p.registration.method = r.Text(0, "method");
        p.registration.cad_from_map.scale = r.Real(1, "scale");
        const Rigid3d rt = r.Pose(2, "rotation and translation");
        p.registration.cad_from_map.rotation = rt.rotation;
        p.registration.cad_from_map.translation = rt.translation;
        p.registration.report_json = r.Text(9, "report_json");
      });
}

std::string ReadCameras(Database& db, const Scope& scope, ProjectFlight& p) {
  return ForEachRow(db, "cameras",
                    ("SELECT id, width, height, fx, fy, cx, cy, k1, k2, p1, p2, k3 FROM cameras" +
                     scope.Where() + " ORDER BY ordinal")
                        .c_str(),
                    [&](Row& r) {
                      Camera c;
                      c.id = r.SmallInt(0, "id", INT32_MIN, INT32_MAX);
                      c.width = r.SmallInt(1, "width", 0, INT32_MAX);
                      c.height = r.SmallInt(2, "height", 0, INT32_MAX);
                      double* params[] = {&c.fx, &c.fy, &c.cx, &c.cy, &c.k1,
                                          &c.k2, &c.p1, &c.p2, &c.k3};
                      const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
                      for (int k = 0; k < 9; ++k) *params[k] = r.Real(3 + k, names[k]);
                      p.map.cameras.push_back(c);
                    });
}

// Keyframes with their map poses, and their CAD poses exactly when the project is registered.
std::string ReadKeyframes(Database& db, const Scope& scope, ProjectFlight& p) {
  return ForEachRow(
      db, "keyframes",
      ("SELECT id, image, timestamp, camera_id, cam_from_map_qw, cam_from_map_qx, cam_from_map_qy,"
       " cam_from_map_qz, cam_from_map_tx, cam_from_map_ty, cam_from_map_tz, cam_from_cad_qw,"
       " cam_from_cad_qx, cam_from_cad_qy, cam_from_cad_qz, cam_from_cad_tx, cam_from_cad_ty,"
       " cam_from_cad_tz FROM keyframes" +
       scope.Where() + " ORDER BY ordinal")
          .c_str(),
      [&](Row& r) {
        Keyframe k;
        k.id = r.Int(0, "id");
        k.image = r.Text(1, "image");
        k.timestamp = r.Real(2, "timestamp");
        k.camera_id = r.SmallInt(3, "camera_id", INT32_MIN, INT32_MAX);
        k.cam_from_world = r.Pose(4, "cam_from_map");
        const bool no_cad = r.AllNull(11, 7, "cam_from_cad");
        if (no_cad && p.registered) r.Fail("cam_from_cad is NULL in a registered project");
        if (!no_cad && !p.registered) r.Fail("cam_from_cad is set but there is no registration");
        if (!no_cad) p.keyframe_cam_from_cad.push_back(r.Pose(11, "cam_from_cad"));
        p.map.keyframes.push_back(k);
      });
}

// Map points with their CAD positions exactly when the project is registered, and from version 2
// their plane. Version 1 has no plane column (a v1 project loads with no planes and no
// assignment); from version 2 on, its absence is a damaged file. The table is read in its own
// order (by id, as SQLite stores it) rather than ORDER BY ordinal, which looks each row up through
// the ordinal index (a fifth of reading a 1M-point project); the rows are then put in ordinal
// order where the two differ. A damaged table is read again in ordinal order, so that the problem
// reported is the first in that order, with its row number, as ever.
std::string ReadMapPoints(Database& db, const Scope& scope, ProjectFlight& p) {
  const bool has_planes = scope.version >= 2;
  std::vector<std::int64_t> ordinals;
  const auto read = [&](bool in_ordinal_order) {
    p.map.points.clear();
    p.point_in_cad.clear();
    p.point_plane.clear();
    ordinals.clear();
    const std::string sql = std::string(
                                "SELECT id, map_x, map_y, map_z, cad_x, cad_y, cad_z, "
                                "reference_keyframe, r, g, b, ordinal") +
                            (has_planes ? ", plane" : "") + " FROM map_points" + scope.Where() +
                            (in_ordinal_order ? " ORDER BY ordinal" : "");
    return ForEachRow(db, "map_points", sql.c_str(), [&](Row& r) {
      MapPoint m;
      m.id = r.Int(0, "id");
      m.position = r.Point(1, "map_xyz");
      const bool no_cad = r.AllNull(4, 3, "cad_xyz");
      if (no_cad && p.registered) r.Fail("cad_xyz is NULL in a registered project");
      if (!no_cad && !p.registered) r.Fail("cad_xyz is set but there is no registration");
      if (!no_cad) p.point_in_cad.push_back(r.Point(4, "cad_xyz"));
      m.reference_keyframe = r.IsNull(7) ? -1 : r.Int(7, "reference_keyframe");
      for (int c = 0; c < 3; ++c)
        m.color[c] = static_cast<std::uint8_t>(r.SmallInt(8 + c, "rgb", 0, 255));
      ordinals.push_back(r.Int(11, "ordinal"));
      if (has_planes) ReadPointPlane(r, 12, p.map.points.size(), p.point_plane);
      p.map.points.push_back(std::move(m));
    });
  };
  if (std::string why = read(false); !why.empty()) return read(true);
  if (std::is_sorted(ordinals.begin(), ordinals.end())) return {};
  std::vector<std::size_t> order(ordinals.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return ordinals[a] < ordinals[b]; });
  const auto permute = [&](auto& values) {
    if (values.size() != order.size()) return;  // absent (unregistered, no planes)
    std::remove_reference_t<decltype(values)> sorted;
    sorted.reserve(values.size());
    for (const std::size_t i : order) sorted.push_back(std::move(values[i]));
    values = std::move(sorted);
  };
  permute(p.map.points);
  permute(p.point_in_cad);
  permute(p.point_plane);
  return {};
}

// Version 2 added the planes.
std::string ReadPlanes(Database& db, const Scope& scope, ProjectFlight& p) {
  if (scope.version < 2) return {};
  return ForEachRow(db, "planes",
                    ("SELECT id, nx, ny, nz, offset, min_x, min_y, min_z, max_x, max_y, max_z, "
                     "rms_m, inlier_count FROM planes" +
                     scope.Where() + " ORDER BY id")
                        .c_str(),
                    [&](Row& r) {
                      // map_points.plane holds indices into the vector: ids must be 0, 1, 2, ...
                      const std::int64_t id = r.Int(0, "id");
                      if (id != static_cast<std::int64_t>(p.planes.size()))
                        return r.Fail("id " + std::to_string(id) + ", expected " +
                                      std::to_string(p.planes.size()) +
                                      " (plane ids are 0, 1, 2, ... without gaps)");
                      ProjectPlane plane;
                      plane.normal = r.Point(1, "normal");
                      plane.offset = r.Real(4, "offset");
                      plane.bounds =
                          Eigen::AlignedBox3d(r.Point(5, "bounds_min"), r.Point(8, "bounds_max"));
                      plane.rms_m = r.Real(11, "rms_m");
                      plane.inlier_count = r.SmallInt(12, "inlier_count", 0, INT32_MAX);
                      p.planes.push_back(plane);
                    });
}

// Version 3 added the measurements; older files have none.
std::string ReadMeasurements(Database& db, const Scope& scope, ProjectFlight& p) {
  if (scope.version < 3) return {};
  return ForEachRow(db, "measurements",
                    ("SELECT id, keyframe_id, from_u, from_v, to_u, to_v, distance_m, sigma_m, "
                     "method, element, created FROM measurements" +
                     scope.Where() + " ORDER BY ordinal")
                        .c_str(),
                    [&](Row& r) {
                      ProjectMeasurement m;
                      m.id = r.Int(0, "id");
                      m.keyframe_id = r.Int(1, "keyframe_id");
                      m.from_px = {r.Real(2, "from_u"), r.Real(3, "from_v")};
                      m.to_px = {r.Real(4, "to_u"), r.Real(5, "to_v")};
                      m.distance_m = r.Real(6, "distance_m");
                      m.sigma_m = r.Real(7, "sigma_m");
                      m.method = r.Text(8, "method");
                      m.element = r.Text(9, "element");
                      m.created = r.Text(10, "created");
                      p.measurements.push_back(std::move(m));
                    });
}

// Version 4 added the region.
std::string ReadRegion(Database& db, ProjectData& p) {
  if (p.schema_version < 4) return {};
  return ForEachRow(db, "region", "SELECT element FROM region ORDER BY ordinal",
                    [&](Row& r) { p.region.push_back(r.Text(0, "element")); });
}

// Version 5 added the keyframe checks.
std::string ReadKeyframeChecks(Database& db, const Scope& scope, ProjectFlight& p) {
  if (scope.version < 5) return {};
  return ForEachRow(
      db, "keyframe_checks",
      ("SELECT keyframe_id, state, windows_expected, windows_agreeing, points, points_on_model, "
       "reason FROM keyframe_checks" +
       scope.Where() + " ORDER BY ordinal")
          .c_str(),
      [&](Row& r) {
        KeyframeCheck c;
        c.keyframe_id = r.Int(0, "keyframe_id");
        c.state = r.Text(1, "state");
        c.windows_expected = r.SmallInt(2, "windows_expected", 0, INT32_MAX);
        c.windows_agreeing = r.SmallInt(3, "windows_agreeing", 0, INT32_MAX);
        c.points = r.SmallInt(4, "points", 0, INT32_MAX);
        c.points_on_model = r.SmallInt(5, "points_on_model", 0, INT32_MAX);
        c.reason = r.Text(6, "reason");
        p.keyframe_checks.push_back(std::move(c));
      });
}

// The observation rows in the table's order (flight, point id, then ordinal), up to the first bad
// row: `problem` names it, and `rows` holds those before it.
struct ObservationRow {
  std::int64_t flight_id = 1, point_id = 0;
  Observation observation;
};
struct ObservationRows {
  std::vector<ObservationRow> rows;
  std::string problem;
};

ObservationRows ReadObservationRows(Database& db, int version) {
  ObservationRows read;
  const bool flights = version >= 7;
  const std::string sql = flights ? "SELECT point_id, keyframe_id, u, v, flight FROM observations "
                                    "ORDER BY flight, point_id, ordinal"
                                  : "SELECT point_id, keyframe_id, u, v FROM observations "
                                    "ORDER BY point_id, ordinal";
  read.problem = ForEachRow(db, "observations", sql.c_str(), [&](Row& r) {
    ObservationRow row;
    row.point_id = r.Int(0, "point_id");
    row.observation.keyframe_id = r.Int(1, "keyframe_id");
    row.observation.pixel = {r.Real(2, "u"), r.Real(3, "v")};
    if (flights) row.flight_id = r.Int(4, "flight");
    if (r.problem().empty()) read.rows.push_back(row);
  });
  return read;
}

// Attaches rows [begin, end) (one flight's) to their map points (which must have been read); the
// first problem, in row order, as reading row by row would have met it. The rows come in point id
// order, so where the points are in id order too (as plumbline writes them) a cursor that moves
// forward finds each one's point; otherwise a hash map.
std::string AttachObservations(const std::vector<ObservationRow>& rows, std::size_t begin,
                               std::size_t end, SlamMap& map) {
  const bool ids_ascending =
      std::is_sorted(map.points.begin(), map.points.end(),
                     [](const MapPoint& a, const MapPoint& b) { return a.id < b.id; });
  std::unordered_map<std::int64_t, std::size_t> point_index;
  if (!ids_ascending) {
    point_index.reserve(map.points.size());
    for (std::size_t i = 0; i < map.points.size(); ++i) point_index.emplace(map.points[i].id, i);
  }
  std::size_t cursor = 0;
  const auto find = [&](std::int64_t point_id) -> MapPoint* {
    if (!ids_ascending) {
      const auto it = point_index.find(point_id);
      return it == point_index.end() ? nullptr : &map.points[it->second];
    }
    if (cursor < map.points.size() && map.points[cursor].id > point_id) {  // rows out of order
      cursor = static_cast<std::size_t>(
          std::lower_bound(map.points.begin(), map.points.end(), point_id,
                           [](const MapPoint& m, std::int64_t id) { return m.id < id; }) -
          map.points.begin());
    }
    while (cursor < map.points.size() && map.points[cursor].id < point_id) ++cursor;
    return cursor < map.points.size() && map.points[cursor].id == point_id ? &map.points[cursor]
                                                                           : nullptr;
  };
  for (std::size_t i = begin; i < end; ++i) {
    const ObservationRow& row = rows[i];
    MapPoint* point = find(row.point_id);
    if (!point)
      return "observations row " + std::to_string(i + 1) + ": refers to map point " +
             std::to_string(row.point_id) + ", which is not in map_points";
    point->observations.push_back(row.observation);
  }
  return {};
}

// Each flight's observations attached to its points; a row of a flight the file does not list is
// a problem.
std::string AttachEveryFlight(const ObservationRows& read, std::vector<ProjectFlight>& flights) {
  const std::vector<ObservationRow>& rows = read.rows;
  for (std::size_t begin = 0, end = 0; begin < rows.size(); begin = end) {
    end = begin;
    while (end < rows.size() && rows[end].flight_id == rows[begin].flight_id) ++end;
    const auto flight = std::find_if(flights.begin(), flights.end(), [&](const ProjectFlight& f) {
      return f.flight_id == rows[begin].flight_id;
    });
    if (flight == flights.end())
      return "observations row " + std::to_string(begin + 1) + ": flight " +
             std::to_string(rows[begin].flight_id) + " is not in the flights table";
    const std::string why = AttachObservations(rows, begin, end, flight->map);
    if (!why.empty()) return flights.size() > 1 ? FlightName(*flight) + ": " + why : why;
  }
  return read.problem;
}

// The flights of a version 7 file (the flights table, by id); an older file's one flight, id 1,
// undated, with the paths of its meta table (already in `first`).
std::string ReadFlights(Database& db, int version, const ProjectFlight& first,
                        std::vector<ProjectFlight>& flights) {
  if (version < 7) {
    flights.push_back(first);
    return {};
  }
  std::string why =
      ForEachRow(db, "flights", "SELECT id, date, images_dir, map_source FROM flights ORDER BY id",
                 [&](Row& r) {
                   ProjectFlight f;
                   f.flight_id = r.Int(0, "id");
                   f.date = r.Text(1, "date");
                   f.images_dir = r.Text(2, "images_dir");
                   f.map_source = r.Text(3, "map_source");
                   if (!f.date.empty() && !IsFlightDate(f.date))
                     r.Fail("date '" + f.date + "' is not a date YYYY-MM-DD");
                   flights.push_back(std::move(f));
                 });
  if (why.empty() && flights.empty()) why = "table flights: no flight";
  return why;
}

// Every table of the file's version, in an order where each table's checks can rely on the
// tables before it (the registration before the poses, the points before their observations);
// the first problem found, naming the flight in a file of several. The observations, the largest
// table, are read meanwhile on a second connection by `observations` (valid() when started), or
// here after the others. The latest flight is the chosen one.
std::string ReadTables(Database& db, ProjectData& p, std::future<ObservationRows>* observations) {
  std::vector<ProjectFlight> flights;
  if (std::string why = ReadFlights(db, p.schema_version, p, flights); !why.empty()) return why;
  if (std::string why = ReadRegion(db, p); !why.empty()) return why;
  using Reader = std::string (*)(Database&, const Scope&, ProjectFlight&);
  const Reader readers[] = {
      ReadRegistration, ReadCameras,      ReadKeyframes,      ReadMapPoints,
      ReadPlanes,       ReadMeasurements, ReadKeyframeChecks, ReadRegistrationDetails};
  for (ProjectFlight& flight : flights) {
    const Scope scope{p.schema_version, flight.flight_id};
    for (const Reader read : readers)
      if (std::string why = read(db, scope, flight); !why.empty())
        return flights.size() > 1 ? FlightName(flight) + ": " + why : why;
  }
  std::optional<ObservationRows> rows;
  if (observations->valid()) rows = observations->get();
  if (!rows) rows = ReadObservationRows(db, p.schema_version);
  if (std::string why = AttachEveryFlight(*rows, flights); !why.empty()) return why;
  static_cast<ProjectFlight&>(p) = std::move(flights.front());
  p.other_flights.assign(std::make_move_iterator(flights.begin() + 1),
                         std::make_move_iterator(flights.end()));
  const Status chosen = SelectFlight(p, "");
  return chosen.ok() ? std::string() : chosen.error().message;
}

// Starts reading the observations on a connection of its own, on another thread, when that
// connection sees the same save as `opened` (the same meta.revision: a save between the two
// opens would otherwise mix two versions of the project); an invalid future otherwise.
std::future<ObservationRows> StartObservations(const std::filesystem::path& file,
                                               const project_schema::OpenedProject& opened) {
  const auto revision = opened.meta.find("revision");
  if (revision == opened.meta.end()) return {};  // written before revisions: read them in line
  Result<project_schema::OpenedProject> second = project_schema::OpenProjectFile(file);
  if (!second.ok()) return {};
  const auto again = second->meta.find("revision");
  if (again == second->meta.end() || again->second != revision->second) return {};
  return std::async(std::launch::async, [db = std::make_shared<Database>(std::move(second->db)),
                                         version = opened.schema_version]() mutable {
    return ReadObservationRows(*db, version);
  });
}

// The project file opened and checked against this build, with the paths its meta table names:
// what LoadProjectPaths answers and LoadProject begins with.
struct OpenedWithPaths {
  project_schema::OpenedProject opened;
  ProjectFilePaths paths;
};

Result<OpenedWithPaths> OpenWithPaths(const std::filesystem::path& file) {
  const std::string name = file.string();
  Result<project_schema::OpenedProject> opened = project_schema::OpenProjectFile(file);
  if (!opened.ok()) return opened.error();
  const std::string version_problem =
      project_schema::VersionProblem(opened->schema_version, opened->written_by);
  if (!version_problem.empty()) return Error{name + ": " + version_problem};
  ProjectFilePaths inputs;
  std::string* paths[] = {&inputs.site_dir, &inputs.cad_model, &inputs.images_dir};
  const char* keys[] = {"site_dir", "cad_model", "images_dir"};
  for (int i = 0; i < 3; ++i) {
    const auto it = opened->meta.find(keys[i]);
    if (it == opened->meta.end()) return Error{name + ": meta." + keys[i] + " is missing"};
    *paths[i] = it->second;
  }
  return OpenedWithPaths{std::move(*opened), std::move(inputs)};
}

}  // namespace

Result<ProjectFilePaths> LoadProjectPaths(const std::filesystem::path& file) {
  Result<OpenedWithPaths> opened = OpenWithPaths(file);
  if (!opened) return opened.error();
  return std::move(opened->paths);
}

Result<ProjectData> LoadProject(const std::filesystem::path& file) {
  const std::string name = file.string();
  Result<OpenedWithPaths> opened_paths = OpenWithPaths(file);
  if (!opened_paths) return opened_paths.error();
  project_schema::OpenedProject* opened = &opened_paths->opened;

  project_schema::RemoveStaleSaveFiles(file);
  ProjectData project;
  project.schema_version = opened->schema_version;
  project.site_dir = opened_paths->paths.site_dir;
  project.cad_model = opened_paths->paths.cad_model;
  project.images_dir = opened_paths->paths.images_dir;
  // Optional keys: files written before issue 12 lack them.
  if (const auto it = opened->meta.find("map_source"); it != opened->meta.end())
    project.map_source = it->second;
  if (const auto it = opened->meta.find("cad_fingerprint"); it != opened->meta.end())
    project.cad_fingerprint = it->second;
  // Written since issue 15 (two writers).
  if (const auto it = opened->meta.find("revision"); it != opened->meta.end())
    project.revision = it->second;
  std::future<ObservationRows> observations = StartObservations(file, *opened);
  if (const std::string why = ReadTables(opened->db, project, &observations); !why.empty())
    return Error{name + ": " + why};
  if (const std::string why = project_schema::FindProblem(project); !why.empty())
    return Error{name + ": " + why};
  return project;
}

}  // namespace plumbline
