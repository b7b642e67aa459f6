// Several flights in one project (schema version 7, issue 17): round trips, the chosen flight,
// adding and choosing flights, refusals, and the migration of a version 6 file.
#include <gtest/gtest.h>

#include "plumbline/project/project_paths.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

using test::ExecSql;
using test::ExpectFlightsEqual;
using test::ExpectProjectsEqual;
using test::MakeSyntheticProject;
using test::ScratchDir;

// A version 6 file written by the build before flights (commit cb35e04; the fuzz corpus's `small`
// project: 8 keyframes, 159 points, 235 observations, 8 keyframe checks), with one measurement and
// one region entry added by SQL.
const std::filesystem::path kVersion6File =
    std::filesystem::path(PLUMBLINE_SOURCE_DIR) / "tests/project/data/v6-small.plumbline";

// Another flight of the synthetic project: the same keyframe and point ids (each flight numbers
// its own map), other poses and points, its own measurement, no planes.
ProjectFlight LaterFlight(const ProjectData& first, const std::string& date) {
  ProjectFlight f = first;
  f.date = date;
  f.images_dir = "flights/" + date + "/images";
  f.map_source = "flights/" + date + "/map";
  for (Keyframe& k : f.map.keyframes) k.cam_from_world.translation.x() += 0.5;
  for (MapPoint& p : f.map.points) p.position.z() -= 0.25;
  f.registration.cad_from_map.scale *= 1.01;
  ApplyRegistration(f);
  f.planes.clear();
  f.point_plane.clear();
  f.measurements.resize(1);
  f.measurements[0].distance_m = 1.875;
  return f;
}

// The synthetic project with three flights, added out of date order.
ProjectData ThreeFlights() {
  ProjectData p = MakeSyntheticProject();
  p.date = "2026-03-02";
  EXPECT_TRUE(AddFlight(p, LaterFlight(p, "2026-05-11")).ok());
  EXPECT_TRUE(AddFlight(p, LaterFlight(p, "2026-04-06")).ok());
  return p;
}

TEST(ProjectFlights, DatesAreCalendarDays) {
  for (const char* good : {"2026-03-02", "2024-02-29", "2000-02-29", "1999-12-31"})
    EXPECT_TRUE(IsFlightDate(good)) << good;
  for (const char* bad :
       {"", "2026-3-02", "2026-13-01", "2026-00-10", "2026-04-31", "2023-02-29", "1900-02-29",
        "2026/03/02", "2026-03-02T10:00", "20260302", "２026-03-02"})
    EXPECT_FALSE(IsFlightDate(bad)) << bad;
}

TEST(ProjectFlights, AddingOneMakesItTheChosenFlightWithTheNextId) {
  const ProjectData p = ThreeFlights();
  EXPECT_EQ(p.flight_id, 3);
  EXPECT_EQ(p.date, "2026-04-06");
  const std::vector<FlightSummary> list = ListFlights(p);
  ASSERT_EQ(list.size(), 3u);
  // By date, not by id.
  EXPECT_EQ(list[0].flight_id, 1);
  EXPECT_EQ(list[1].flight_id, 3);
  EXPECT_EQ(list[2].flight_id, 2);
  EXPECT_EQ(list[2].date, "2026-05-11");
}

TEST(ProjectFlights, ADateGivenTwiceOrMalformedIsRefusedAndNothingChanges) {
  ProjectData p = ThreeFlights();
  const ProjectData before = p;
  Status twice = AddFlight(p, LaterFlight(p, "2026-05-11"));
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.error().message,
            "the project already has a flight on 2026-05-11 (flight 2); give another date");
  Status bad = AddFlight(p, LaterFlight(p, "2026-05-32"));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "flight date '2026-05-32' is not a date YYYY-MM-DD");
  ExpectProjectsEqual(before, p);
}

TEST(ProjectFlights, AFlightIsChosenByDateNumberOrAsTheLatest) {
  ProjectData p = ThreeFlights();
  ASSERT_TRUE(SelectFlight(p, "2026-03-02").ok());
  EXPECT_EQ(p.flight_id, 1);
  EXPECT_EQ(p.planes.size(), 3u);  // the first flight's own planes came with it
  ASSERT_TRUE(SelectFlight(p, "3").ok());
  EXPECT_EQ(p.date, "2026-04-06");
  ASSERT_TRUE(SelectFlight(p, "latest").ok());
  EXPECT_EQ(p.date, "2026-05-11");
  ASSERT_TRUE(SelectFlight(p, "").ok());
  EXPECT_EQ(p.flight_id, 2);
  // The others stay in id order whatever was chosen.
  ASSERT_EQ(p.other_flights.size(), 2u);
  EXPECT_EQ(p.other_flights[0].flight_id, 1);
  EXPECT_EQ(p.other_flights[1].flight_id, 3);
  for (const char* missing : {"2026-01-01", "4", "0", "first", "2x"}) {
    Status s = SelectFlight(p, missing);
    ASSERT_FALSE(s.ok()) << missing;
    EXPECT_EQ(s.error().message,
              std::string("no flight '") + missing +
                  "' (a date YYYY-MM-DD, a flight number or 'latest'); the project's flights: 1 "
                  "(2026-03-02), 3 (2026-04-06), 2 (2026-05-11)");
  }
  EXPECT_EQ(p.flight_id, 2);
}

TEST(ProjectFlights, EveryFlightRoundTripsBitForBitAndTheLatestIsChosenOnLoad) {
  ScratchDir dir;
  ProjectData p = ThreeFlights();
  ASSERT_TRUE(SelectFlight(p, "1").ok());  // saved with the first chosen
  ASSERT_TRUE(SaveProject(p, dir / "three.plumbline").ok());
  Result<ProjectData> back = LoadProject(dir / "three.plumbline");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->flight_id, 2);  // the latest, 2026-05-11
  ASSERT_TRUE(SelectFlight(p, "latest").ok());
  p.revision = back->revision;
  ExpectProjectsEqual(p, *back);
}

TEST(ProjectFlights, ASaveOfOneFlightKeepsTheOthers) {
  ScratchDir dir;
  const auto file = dir / "p.plumbline";
  ASSERT_TRUE(SaveProject(ThreeFlights(), file).ok());
  Result<ProjectData> loaded = LoadProject(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_TRUE(SelectFlight(*loaded, "2026-04-06").ok());
  loaded->measurements.clear();  // an edit of flight 3 only
  ASSERT_TRUE(SaveProject(*loaded, file, {.expected_revision = loaded->revision}).ok());
  Result<ProjectData> again = LoadProject(file);
  ASSERT_TRUE(again.ok()) << again.error().message;
  ASSERT_TRUE(SelectFlight(*again, "3").ok());
  EXPECT_TRUE(again->measurements.empty());
  ASSERT_TRUE(SelectFlight(*again, "2").ok());
  EXPECT_EQ(again->measurements.size(), 1u);
  ASSERT_TRUE(SelectFlight(*again, "1").ok());
  EXPECT_EQ(again->measurements.size(), 2u);
}

TEST(ProjectFlights, AVersion6FileLoadsAsOneUndatedFlightAndSavesAsVersion7) {
  ScratchDir dir;
  Result<ProjectData> v6 = LoadProject(kVersion6File);
  ASSERT_TRUE(v6.ok()) << v6.error().message;
  EXPECT_EQ(v6->schema_version, 6);
  EXPECT_EQ(v6->flight_id, 1);
  EXPECT_EQ(v6->date, "");
  EXPECT_TRUE(v6->other_flights.empty());
  EXPECT_EQ(v6->images_dir, "mini/images");
  EXPECT_EQ(v6->map_source, "mini/map/colmap");
  EXPECT_EQ(v6->map.keyframes.size(), 8u);
  EXPECT_EQ(v6->map.points.size(), 159u);
  EXPECT_EQ(v6->keyframe_checks.size(), 8u);
  ASSERT_EQ(v6->measurements.size(), 1u);
  EXPECT_EQ(v6->measurements[0].distance_m, 1.2345);
  EXPECT_EQ(v6->region, std::vector<std::string>{"IfcWindow_W1"});
  EXPECT_TRUE(v6->registered);
  std::size_t observations = 0;
  for (const MapPoint& m : v6->map.points) observations += m.observations.size();
  EXPECT_EQ(observations, 235u);

  const auto file = dir / "migrated.plumbline";
  ASSERT_TRUE(SaveProject(*v6, file).ok());
  Result<ProjectData> v7 = LoadProject(file);
  ASSERT_TRUE(v7.ok()) << v7.error().message;
  EXPECT_EQ(v7->schema_version, kProjectSchemaVersion);
  v6->schema_version = kProjectSchemaVersion;
  v6->revision = v7->revision;
  ExpectProjectsEqual(*v6, *v7);

  // A dated later flight beside the undated one: the latest is the dated one.
  ProjectFlight later = *v7;
  later.date = "2027-01-15";
  ASSERT_TRUE(AddFlight(*v7, later).ok());
  ASSERT_TRUE(SaveProject(*v7, file, {.expected_revision = v7->revision}).ok());
  Result<ProjectData> two = LoadProject(file);
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two->date, "2027-01-15");
  ASSERT_TRUE(SelectFlight(*two, "1").ok());
  ExpectFlightsEqual(*v6, *two);
}

TEST(ProjectFlights, AFileWhoseFlightsDisagreeIsRefusedNamingTheFlight) {
  ScratchDir dir;
  const auto file = dir / "p.plumbline";
  ASSERT_TRUE(SaveProject(ThreeFlights(), file).ok());
  const auto refused = [&](const std::string& sql) {
    const auto copy = dir / "damaged.plumbline";
    std::filesystem::copy_file(file, copy, std::filesystem::copy_options::overwrite_existing);
    ExecSql(copy, sql);
    Result<ProjectData> p = LoadProject(copy);
    return p.ok() ? std::string("loaded") : p.error().message;
  };
  const std::string name = (dir / "damaged.plumbline").string() + ": ";
  EXPECT_EQ(refused("UPDATE flights SET date = '2026-05-11' WHERE id = 3"),
            name + "flight 3: date 2026-05-11 is used twice");
  EXPECT_EQ(refused("UPDATE flights SET date = '11.05.2026' WHERE id = 2"),
            name + "flights row 2: date '11.05.2026' is not a date YYYY-MM-DD");
  EXPECT_EQ(refused("DELETE FROM flights"), name + "table flights: no flight");
  // Flight 9's rows sort after flights 1 and 2, which hold the synthetic map's tracks each.
  std::size_t per_flight = 0;
  for (const MapPoint& m : MakeSyntheticProject().map.points) per_flight += m.observations.size();
  EXPECT_EQ(refused("UPDATE observations SET flight = 9 WHERE flight = 3"),
            name + "observations row " + std::to_string(2 * per_flight + 1) +
                ": flight 9 is not in the flights table");
  EXPECT_EQ(refused("UPDATE measurements SET keyframe_id = 99 WHERE flight = 2"),
            name +
                "flight 2 (2026-05-11): measurement 40: refers to keyframe 99, which is not "
                "there");
  EXPECT_EQ(refused("DELETE FROM registration WHERE id = 3"),
            name +
                "flight 3 (2026-04-06): keyframes row 1: cam_from_cad is set but there is no "
                "registration");
}

// A copy of a project elsewhere (the GUI tests' copies, Save As) keeps every flight's inputs.
TEST(ProjectFlights, MovingAProjectRebasesEveryFlightsInputs) {
  const ProjectData before = ThreeFlights();
  ProjectData p = before;
  RebaseInputPaths(p, "/data/site/p.plumbline", "/data/copies/p.plumbline");
  ASSERT_EQ(p.other_flights.size(), 2u);
  auto expect_rebased = [](const ProjectFlight& was, const ProjectFlight& is) {
    for (auto field : {&ProjectFlight::images_dir, &ProjectFlight::map_source}) {
      ASSERT_TRUE(std::filesystem::path(was.*field).is_relative()) << was.*field;
      EXPECT_EQ(is.*field, (was.*field).empty() ? "" : "../site/" + was.*field) << is.date;
    }
  };
  expect_rebased(before, p);
  for (std::size_t i = 0; i < p.other_flights.size(); ++i)
    expect_rebased(before.other_flights[i], p.other_flights[i]);
}

}  // namespace
}  // namespace plumbline
