#include "project_write.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "project_schema.hpp"

namespace plumbline::project_write {
namespace {

using sqlite::Statement;

// Binds a pose as qw qx qy qz tx ty tz starting at parameter `first`. Doubles are bound as
// doubles: SQLite stores the 8 IEEE bytes, so values come back bit for bit.
void BindPose(Statement& s, int first, const Rigid3d& pose) {
  const Eigen::Quaterniond& q = pose.rotation;
  const double v[] = {
      q.w(), q.x(), q.y(), q.z(), pose.translation.x(), pose.translation.y(), pose.translation.z()};
  for (int i = 0; i < 7; ++i) s.Bind(first + i, v[i]);
}

void BindPoint(Statement& s, int first, const Eigen::Vector3d& p) {
  for (int i = 0; i < 3; ++i) s.Bind(first + i, p[i]);
}

void BindNulls(Statement& s, int first, int count) {
  for (int i = 0; i < count; ++i) s.BindNull(first + i);
}

bool WriteCamerasOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s =
      db.Prepare("INSERT INTO cameras VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  const std::vector<Camera>& cameras = project.map.cameras;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Camera& c = cameras[i];
    s->Bind(1, c.id);
    s->Bind(2, static_cast<std::int64_t>(i));
    s->Bind(3, c.width);
    s->Bind(4, c.height);
    const double params[] = {c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3};
    for (int k = 0; k < 9; ++k) s->Bind(5 + k, params[k]);
    s->Bind(14, project.flight_id);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteKeyframesOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s = db.Prepare(
      "INSERT INTO keyframes VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  const std::vector<Keyframe>& keyframes = project.map.keyframes;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const Keyframe& k = keyframes[i];
    s->Bind(1, k.id);
    s->Bind(2, static_cast<std::int64_t>(i));
    s->Bind(3, k.image);
    s->Bind(4, k.timestamp);
    s->Bind(5, k.camera_id);
    BindPose(*s, 6, k.cam_from_world);
    if (project.registered) {
      BindPose(*s, 13, project.keyframe_cam_from_cad[i]);
    } else {
      BindNulls(*s, 13, 7);
    }
    s->Bind(20, project.flight_id);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteMapPointsOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s =
      db.Prepare("INSERT INTO map_points VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  const std::vector<MapPoint>& points = project.map.points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const MapPoint& p = points[i];
    s->Bind(1, p.id);
    s->Bind(2, static_cast<std::int64_t>(i));
    BindPoint(*s, 3, p.position);
    if (project.registered) {
      BindPoint(*s, 6, project.point_in_cad[i]);
    } else {
      BindNulls(*s, 6, 3);
    }
    // -1 (no source keyframe) is stored as NULL, so that every non-NULL value is a keyframe id.
    if (p.reference_keyframe == -1) {
      s->BindNull(9);
    } else {
      s->Bind(9, p.reference_keyframe);
    }
    for (int c = 0; c < 3; ++c) s->Bind(10 + c, static_cast<int>(p.color[c]));
    // Unlike reference_keyframe, an outlier is stored as -1 and NULL means "no assignment" (planes
    // never fitted): a fit that found no plane assigns every point -1, and that must come back as
    // such, not as "never fitted".
    if (project.point_plane.empty()) {
      s->BindNull(13);
    } else {
      s->Bind(13, project.point_plane[i]);
    }
    s->Bind(14, project.flight_id);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteObservationsOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s = db.Prepare("INSERT INTO observations VALUES (?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  for (const MapPoint& p : project.map.points) {
    for (std::size_t j = 0; j < p.observations.size(); ++j) {
      const Observation& o = p.observations[j];
      s->Bind(1, p.id);
      s->Bind(2, static_cast<std::int64_t>(j));
      s->Bind(3, o.keyframe_id);
      s->Bind(4, o.pixel.x());
      s->Bind(5, o.pixel.y());
      s->Bind(6, project.flight_id);
      if (!s->Run()) return false;
    }
  }
  return true;
}

bool WriteRegistrationOf(sqlite::Database& db, const ProjectFlight& project) {
  if (!project.registered) return true;  // no row: not registered
  std::optional<Statement> s =
      db.Prepare("INSERT INTO registration VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  const RegistrationRecord& r = project.registration;
  s->Bind(1, project.flight_id);
  s->Bind(2, r.method);
  s->Bind(3, r.cad_from_map.scale);
  const Eigen::Quaterniond& q = r.cad_from_map.rotation;
  const double v[] = {q.w(),
                      q.x(),
                      q.y(),
                      q.z(),
                      r.cad_from_map.translation.x(),
                      r.cad_from_map.translation.y(),
                      r.cad_from_map.translation.z()};
  for (int i = 0; i < 7; ++i) s->Bind(4 + i, v[i]);
  s->Bind(11, r.report_json);
  if (!s->Run()) return false;
  std::optional<Statement> details =
      db.Prepare("INSERT INTO registration_details VALUES (?, ?, ?, ?, ?, ?)");
  if (!details) return false;
  details->Bind(1, project.flight_id);
  details->Bind(2, r.scale_sigma_rel);
  details->Bind(3, r.rotation_sigma_deg);
  details->Bind(4, r.translation_sigma_m);
  details->Bind(5, r.keyframe0);
  details->Bind(6, r.keyframe1);
  return details->Run();
}

bool WritePlanesOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s =
      db.Prepare("INSERT INTO planes VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  for (std::size_t i = 0; i < project.planes.size(); ++i) {
    const ProjectPlane& plane = project.planes[i];
    // The id is the index into ProjectData::planes, which is what map_points.plane holds.
    s->Bind(1, static_cast<std::int64_t>(i));
    BindPoint(*s, 2, plane.normal);
    s->Bind(5, plane.offset);
    BindPoint(*s, 6, plane.bounds.min());
    BindPoint(*s, 9, plane.bounds.max());
    s->Bind(12, plane.rms_m);
    s->Bind(13, plane.inlier_count);
    s->Bind(14, project.flight_id);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteMeasurementsOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s =
      db.Prepare("INSERT INTO measurements VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  for (std::size_t i = 0; i < project.measurements.size(); ++i) {
    const ProjectMeasurement& m = project.measurements[i];
    s->Bind(1, m.id);
    s->Bind(2, static_cast<std::int64_t>(i));
    s->Bind(3, m.keyframe_id);
    const double v[] = {m.from_px.x(), m.from_px.y(), m.to_px.x(),
                        m.to_px.y(),   m.distance_m,  m.sigma_m};
    for (int k = 0; k < 6; ++k) s->Bind(4 + k, v[k]);
    s->Bind(10, m.method);
    s->Bind(11, m.element);
    s->Bind(12, m.created);
    s->Bind(13, project.flight_id);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteKeyframeChecksOf(sqlite::Database& db, const ProjectFlight& project) {
  std::optional<Statement> s =
      db.Prepare("INSERT INTO keyframe_checks VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!s) return false;
  for (std::size_t i = 0; i < project.keyframe_checks.size(); ++i) {
    const KeyframeCheck& c = project.keyframe_checks[i];
    s->Bind(1, c.keyframe_id);
    s->Bind(2, static_cast<std::int64_t>(i));
    s->Bind(3, c.state);
    s->Bind(4, c.windows_expected);
    s->Bind(5, c.windows_agreeing);
    s->Bind(6, c.points);
    s->Bind(7, c.points_on_model);
    s->Bind(8, c.reason);
    s->Bind(9, project.flight_id);
    if (!s->Run()) return false;
  }
  return true;
}

// The project's flights in flight_id order: the chosen one among the others.
std::vector<const ProjectFlight*> FlightsOf(const ProjectData& project) {
  std::vector<const ProjectFlight*> flights{&project};
  for (const ProjectFlight& f : project.other_flights) flights.push_back(&f);
  std::sort(flights.begin(), flights.end(), [](const ProjectFlight* a, const ProjectFlight* b) {
    return a->flight_id < b->flight_id;
  });
  return flights;
}

bool EveryFlight(sqlite::Database& db, const ProjectData& project,
                 bool (*write)(sqlite::Database&, const ProjectFlight&)) {
  for (const ProjectFlight* flight : FlightsOf(project))
    if (!write(db, *flight)) return false;
  return true;
}

}  // namespace

bool WriteFlights(sqlite::Database& db, const ProjectData& project) {
  std::optional<Statement> s = db.Prepare("INSERT INTO flights VALUES (?, ?, ?, ?)");
  if (!s) return false;
  for (const ProjectFlight* f : FlightsOf(project)) {
    s->Bind(1, f->flight_id);
    s->Bind(2, f->date);
    s->Bind(3, f->images_dir);
    s->Bind(4, f->map_source);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteCameras(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteCamerasOf);
}
bool WriteKeyframes(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteKeyframesOf);
}
bool WriteMapPoints(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteMapPointsOf);
}
bool WriteObservations(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteObservationsOf) && db.Exec(project_schema::kIndexes);
}
bool WriteRegistration(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteRegistrationOf);
}
bool WritePlanes(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WritePlanesOf);
}
bool WriteMeasurements(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteMeasurementsOf);
}
bool WriteKeyframeChecks(sqlite::Database& db, const ProjectData& project) {
  return EveryFlight(db, project, WriteKeyframeChecksOf);
}

bool WriteRegion(sqlite::Database& db, const ProjectData& project) {
  std::optional<Statement> s = db.Prepare("INSERT INTO region VALUES (?, ?)");
  if (!s) return false;
  for (std::size_t i = 0; i < project.region.size(); ++i) {
    s->Bind(1, static_cast<std::int64_t>(i));
    s->Bind(2, project.region[i]);
    if (!s->Run()) return false;
  }
  return true;
}

bool WriteMeta(sqlite::Database& db, const ProjectData& project) {
  std::optional<Statement> s = db.Prepare("INSERT INTO meta VALUES (?, ?)");
  if (!s) return false;
  const std::pair<const char*, std::string> rows[] = {
      {"format", project_schema::kFormat},
      {"schema_version", std::to_string(kProjectSchemaVersion)},
      {"site_dir", project.site_dir},
      {"cad_model", project.cad_model},
      {"images_dir", project.images_dir},
      {"map_source", project.map_source},
      {"cad_fingerprint", project.cad_fingerprint},
      {"written_by", std::string("plumbline ") + PLUMBLINE_VERSION},
  };
  for (const auto& [key, value] : rows) {
    s->Bind(1, std::string_view(key));
    s->Bind(2, value);
    if (!s->Run()) return false;
  }
  return true;
}

}  // namespace plumbline::project_write
