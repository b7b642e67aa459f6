// Shared by the project tests: a synthetic project with known content, a bit-exact field-by-field
// comparison, a scratch folder that cleans up after itself, and raw SQL on a saved file (to make
// the damaged and foreign files that LoadProject must refuse).
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "plumbline/project/project.hpp"

namespace plumbline::test {

// Uniform in [lo, hi) from the engine's raw output (bit-for-bit the same on every library).
inline double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// Three planes (full-precision values; bounds of their points) and every fourth point an outlier,
// so that each plane index and -1 occur. The format does not check that the points lie on the
// planes, so neither does this.
inline void AddSyntheticPlanes(ProjectData& p, std::mt19937& rng) {
  p.planes.assign(3, ProjectPlane{});
  p.point_plane.resize(p.map.points.size());
  for (std::size_t i = 0; i < p.map.points.size(); ++i) {
    const int k = i % 4 == 3 ? -1 : static_cast<int>(i % 4);
    p.point_plane[i] = k;
    if (k < 0) continue;
    p.planes[k].bounds.extend(p.point_in_cad[i]);
    ++p.planes[k].inlier_count;
  }
  for (ProjectPlane& plane : p.planes) {
    plane.normal =
        Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)).normalized();
    plane.offset = Uniform(rng, -40, 40);
    plane.rms_m = Uniform(rng, 0, 0.02);
  }
}

// Two measurements (schema version 3) on keyframes 3 and 1000000000000, full-precision values, one
// without an element and with non-ASCII text in the other.
inline void AddSyntheticMeasurements(ProjectData& p, std::mt19937& rng) {
  const std::int64_t keyframes[] = {3, 1000000000000};
  for (int i = 0; i < 2; ++i) {
    ProjectMeasurement m;
    m.id = 40 - 31 * i;  // 40, 9: order must come from the file, not from the ids
    m.keyframe_id = keyframes[i];
    m.from_px = {Uniform(rng, 0, 1920), Uniform(rng, 0, 1080)};
    m.to_px = {Uniform(rng, 0, 1920), Uniform(rng, 0, 1080)};
    m.distance_m = Uniform(rng, 0.5, 3);
    m.sigma_m = Uniform(rng, 0, 0.01);
    m.method = i ? "paper" : "plane";
    m.element = i ? "" : "IfcWindow_Fenêtre_1hOSvn6df7F8_7GcBWlR72";
    m.created = "2024-09-17T10:0" + std::to_string(i) + ":00Z";
    p.measurements.push_back(m);
  }
}

// Two distorted cameras (ids 4 and 2, in that order), five keyframes whose ids are not in capture
// order, `num_points` points with 2-4 observations each (full-precision pixels), one point without
// a source keyframe, and a registration applied to everything, with planes (AddSyntheticPlanes).
inline ProjectData MakeSyntheticProject(int num_points = 40, bool registered = true) {
  std::mt19937 rng(20240917u);
  ProjectData p;
  p.site_dir = "../sites/paper";
  p.cad_model = "/data/models/duplex façade.ifc";  // non-ASCII and a space survive as UTF-8
  p.images_dir = "images";
  Camera a;
  a.id = 4, a.width = 1920, a.height = 1080, a.fx = 1400.123456789, a.fy = 1399.987654321;
  a.cx = 959.5 + 1e-9, a.cy = 539.5 - 1e-9;
  a.k1 = -0.081234, a.k2 = 0.0123, a.p1 = 1.5e-4, a.p2 = -2.25e-4, a.k3 = -0.0012;
  Camera b = a;
  b.id = 2, b.width = 4000, b.height = 3000, b.fx = b.fy = 3000.0 / 3.0 + 0.1;
  b.k1 = 0.1 / 3.0, b.k2 = 0, b.p1 = 0, b.p2 = 1e-300, b.k3 = 0;
  p.map.cameras = {a, b};
  const std::int64_t ids[] = {7, 3, 12, 5, 1000000000000};
  for (int i = 0; i < 5; ++i) {
    Keyframe k;
    k.id = ids[i];
    k.image = i == 2 ? "" : "frame " + std::to_string(ids[i]) + ".png";
    k.timestamp = 0.1 * i + 1.0 / 3.0;
    k.camera_id = i % 2 ? 2 : 4;
    const Eigen::Vector3d axis(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    k.cam_from_world =
        Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, 3), axis.normalized())),
                {Uniform(rng, -5, 5), Uniform(rng, -5, 5), Uniform(rng, -5, 5)});
    p.map.keyframes.push_back(k);
  }
  for (int i = 0; i < num_points; ++i) {
    MapPoint m;
    m.id = 5000 - 7 * i;  // descending: order must come from the file, not from the ids
    m.position = {Uniform(rng, -20, 20), Uniform(rng, -5, 5), Uniform(rng, 3, 30)};
    const int track = 2 + static_cast<int>(rng() % 3);
    for (int j = 0; j < track; ++j)
      m.observations.push_back(
          {ids[(i + 2 * j) % 5], {Uniform(rng, 0, 1920), Uniform(rng, 0, 1080)}});
    m.reference_keyframe = i == 3 ? -1 : m.observations.back().keyframe_id;
    m.color << static_cast<std::uint8_t>(rng() % 256), 0, 255;
    p.map.points.push_back(m);
  }
  if (registered) {
    p.registration.method = "refined";
    p.registration.cad_from_map =
        Sim3d(2.718281828459045, Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2), {12.5, -3.25, 1e-7});
    p.registration.report_json = R"({"method": "refined", "residuals": {"rms_px": 0.31}})";
    // Typed fields (schema version 6): not derivable from report_json, so a round trip shows them.
    p.registration.scale_sigma_rel = 1.0 / 3e4;
    p.registration.rotation_sigma_deg = 0.0123456789;
    p.registration.translation_sigma_m = 4.2e-3;
    p.registration.keyframe0 = p.map.keyframes[1].id;
    p.registration.keyframe1 = p.map.keyframes[2].id;
    ApplyRegistration(p);
    AddSyntheticPlanes(p, rng);
  }
  AddSyntheticMeasurements(p, rng);
  // A region (schema version 4) in selection order, not name order, one name non-ASCII.
  p.region = {"IfcWindow_S1-03_2OLpx1mLH2DuRXoC$ZfVGc", "IfcWallStandardCase_Façade_0K",
              "IfcColumn_C1"};
  return p;
}

// Doubles compared by their bits: the format promises exact round trips, not 1e-15.
inline void ExpectSameBits(double want, double got, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(got))
      << what << ": want " << want << ", got " << got;
}

inline void ExpectSamePose(const Rigid3d& want, const Rigid3d& got, const std::string& what) {
  for (int k = 0; k < 4; ++k)
    ExpectSameBits(want.rotation.coeffs()[k], got.rotation.coeffs()[k], what + " rotation");
  for (int k = 0; k < 3; ++k)
    ExpectSameBits(want.translation[k], got.translation[k], what + " translation");
}

// One flight's fields, bit for bit.
inline void ExpectFlightsEqual(const ProjectFlight& want, const ProjectFlight& got) {
  EXPECT_EQ(want.flight_id, got.flight_id);
  EXPECT_EQ(want.date, got.date);
  EXPECT_EQ(want.images_dir, got.images_dir);
  EXPECT_EQ(want.map_source, got.map_source);
  ASSERT_EQ(want.keyframe_checks.size(), got.keyframe_checks.size());
  for (std::size_t i = 0; i < want.keyframe_checks.size(); ++i) {
    const KeyframeCheck &a = want.keyframe_checks[i], &b = got.keyframe_checks[i];
    EXPECT_EQ(a.keyframe_id, b.keyframe_id);
    EXPECT_EQ(a.state, b.state);
    EXPECT_EQ(a.windows_expected, b.windows_expected);
    EXPECT_EQ(a.windows_agreeing, b.windows_agreeing);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.points_on_model, b.points_on_model);
    EXPECT_EQ(a.reason, b.reason);
  }
  ASSERT_EQ(want.map.cameras.size(), got.map.cameras.size());
  for (std::size_t i = 0; i < want.map.cameras.size(); ++i) {
    const Camera &w = want.map.cameras[i], &g = got.map.cameras[i];
    EXPECT_EQ(w.id, g.id);
    EXPECT_EQ(w.width, g.width);
    EXPECT_EQ(w.height, g.height);
    const double wp[] = {w.fx, w.fy, w.cx, w.cy, w.k1, w.k2, w.p1, w.p2, w.k3};
    const double gp[] = {g.fx, g.fy, g.cx, g.cy, g.k1, g.k2, g.p1, g.p2, g.k3};
    for (int k = 0; k < 9; ++k)
      ExpectSameBits(wp[k], gp[k], "camera parameter " + std::to_string(k));
  }
  ASSERT_EQ(want.map.keyframes.size(), got.map.keyframes.size());
  for (std::size_t i = 0; i < want.map.keyframes.size(); ++i) {
    const Keyframe &w = want.map.keyframes[i], &g = got.map.keyframes[i];
    EXPECT_EQ(w.id, g.id);
    EXPECT_EQ(w.image, g.image);
    EXPECT_EQ(w.camera_id, g.camera_id);
    ExpectSameBits(w.timestamp, g.timestamp, "timestamp");
    ExpectSamePose(w.cam_from_world, g.cam_from_world, "keyframe " + std::to_string(w.id));
  }
  ASSERT_EQ(want.map.points.size(), got.map.points.size());
  for (std::size_t i = 0; i < want.map.points.size(); ++i) {
    const MapPoint &w = want.map.points[i], &g = got.map.points[i];
    EXPECT_EQ(w.id, g.id);
    EXPECT_EQ(w.reference_keyframe, g.reference_keyframe);
    EXPECT_EQ(w.color, g.color);
    for (int k = 0; k < 3; ++k) ExpectSameBits(w.position[k], g.position[k], "point position");
    ASSERT_EQ(w.observations.size(), g.observations.size());
    for (std::size_t j = 0; j < w.observations.size(); ++j) {
      EXPECT_EQ(w.observations[j].keyframe_id, g.observations[j].keyframe_id);
      ExpectSameBits(w.observations[j].pixel.x(), g.observations[j].pixel.x(), "u");
      ExpectSameBits(w.observations[j].pixel.y(), g.observations[j].pixel.y(), "v");
    }
  }
  ASSERT_EQ(want.registered, got.registered);
  EXPECT_EQ(want.registration.method, got.registration.method);
  EXPECT_EQ(want.registration.report_json, got.registration.report_json);
  ExpectSameBits(want.registration.scale_sigma_rel, got.registration.scale_sigma_rel,
                 "scale_sigma_rel");
  ExpectSameBits(want.registration.rotation_sigma_deg, got.registration.rotation_sigma_deg,
                 "rotation_sigma_deg");
  ExpectSameBits(want.registration.translation_sigma_m, got.registration.translation_sigma_m,
                 "translation_sigma_m");
  EXPECT_EQ(want.registration.keyframe0, got.registration.keyframe0);
  EXPECT_EQ(want.registration.keyframe1, got.registration.keyframe1);
  const Sim3d &ws = want.registration.cad_from_map, &gs = got.registration.cad_from_map;
  ExpectSameBits(ws.scale, gs.scale, "scale");
  ExpectSamePose(Rigid3d(ws.rotation, ws.translation), Rigid3d(gs.rotation, gs.translation),
                 "cad_from_map");
  ASSERT_EQ(want.keyframe_cam_from_cad.size(), got.keyframe_cam_from_cad.size());
  for (std::size_t i = 0; i < want.keyframe_cam_from_cad.size(); ++i)
    ExpectSamePose(want.keyframe_cam_from_cad[i], got.keyframe_cam_from_cad[i], "cam_from_cad");
  ASSERT_EQ(want.point_in_cad.size(), got.point_in_cad.size());
  for (std::size_t i = 0; i < want.point_in_cad.size(); ++i)
    for (int k = 0; k < 3; ++k)
      ExpectSameBits(want.point_in_cad[i][k], got.point_in_cad[i][k], "cad xyz");
  ASSERT_EQ(want.planes.size(), got.planes.size());
  for (std::size_t i = 0; i < want.planes.size(); ++i) {
    const ProjectPlane &w = want.planes[i], &g = got.planes[i];
    const std::string name = "plane " + std::to_string(i);
    for (int k = 0; k < 3; ++k) {
      ExpectSameBits(w.normal[k], g.normal[k], name + " normal");
      ExpectSameBits(w.bounds.min()[k], g.bounds.min()[k], name + " bounds min");
      ExpectSameBits(w.bounds.max()[k], g.bounds.max()[k], name + " bounds max");
    }
    ExpectSameBits(w.offset, g.offset, name + " offset");
    ExpectSameBits(w.rms_m, g.rms_m, name + " rms_m");
    EXPECT_EQ(w.inlier_count, g.inlier_count) << name;
  }
  EXPECT_EQ(want.point_plane, got.point_plane);
  ASSERT_EQ(want.measurements.size(), got.measurements.size());
  for (std::size_t i = 0; i < want.measurements.size(); ++i) {
    const ProjectMeasurement &w = want.measurements[i], &g = got.measurements[i];
    const std::string name = "measurement " + std::to_string(i);
    EXPECT_EQ(w.id, g.id) << name;
    EXPECT_EQ(w.keyframe_id, g.keyframe_id) << name;
    for (int k = 0; k < 2; ++k) {
      ExpectSameBits(w.from_px[k], g.from_px[k], name + " from_px");
      ExpectSameBits(w.to_px[k], g.to_px[k], name + " to_px");
    }
    ExpectSameBits(w.distance_m, g.distance_m, name + " distance_m");
    ExpectSameBits(w.sigma_m, g.sigma_m, name + " sigma_m");
    EXPECT_EQ(w.method, g.method) << name;
    EXPECT_EQ(w.element, g.element) << name;
    EXPECT_EQ(w.created, g.created) << name;
  }
}

// The whole project: what all flights share, the chosen flight and every other flight.
inline void ExpectProjectsEqual(const ProjectData& want, const ProjectData& got) {
  EXPECT_EQ(want.schema_version, got.schema_version);
  EXPECT_EQ(want.site_dir, got.site_dir);
  EXPECT_EQ(want.cad_model, got.cad_model);
  EXPECT_EQ(want.cad_fingerprint, got.cad_fingerprint);
  EXPECT_EQ(want.region, got.region);
  ExpectFlightsEqual(want, got);
  ASSERT_EQ(want.other_flights.size(), got.other_flights.size());
  for (std::size_t i = 0; i < want.other_flights.size(); ++i)
    ExpectFlightsEqual(want.other_flights[i], got.other_flights[i]);
}

// A fresh folder under the build tree for the running test, removed when the test ends.
class ScratchDir {
 public:
  ScratchDir() {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    // Parameterised tests have '/' in their names; one folder level per test keeps cleanup whole.
    std::string name = std::string(t->test_suite_name()) + "." + t->name();
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = std::filesystem::path(PLUMBLINE_BINARY_DIR) / "test_tmp" / "project" / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }
  // Names of everything in the folder, sorted, to prove a save left nothing behind.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// Runs SQL on a file (creating it if needed), as another program would; fails the test on error.
inline void ExecSql(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  EXPECT_EQ(rc, SQLITE_OK) << sql << ": " << (message ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
}

// Asserts an error whose message names `file` (and contains `also`, when given).
template <class R>
void ExpectErrorNaming(const R& result, const std::filesystem::path& file,
                       const std::string& also = "") {
  ASSERT_FALSE(result.ok()) << "expected an error naming " << file;
  const std::string& m = result.error().message;
  EXPECT_NE(m.find(file.string()), std::string::npos) << m;
  if (!also.empty()) {
    EXPECT_NE(m.find(also), std::string::npos) << "want '" << also << "' in: " << m;
  }
}

}  // namespace plumbline::test
