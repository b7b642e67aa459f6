// A project's flights (issue 17): listing them, choosing one, adding one.
#include <algorithm>
#include <charconv>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "plumbline/project/project.hpp"

namespace plumbline {
namespace {

bool LeapYear(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// The flights in listing order: undated first (an older file's one flight), then by date, then id.
bool ListedBefore(const FlightSummary& a, const FlightSummary& b) {
  return std::pair(a.date, a.flight_id) < std::pair(b.date, b.flight_id);
}

std::string Listing(const std::vector<FlightSummary>& flights) {
  std::string out;
  for (const FlightSummary& f : flights)
    out += (out.empty() ? "" : ", ") + std::to_string(f.flight_id) + " (" +
           (f.date.empty() ? "undated" : f.date) + ")";
  return out;
}

ProjectFlight* FlightWithId(ProjectData& project, std::int64_t id) {
  if (project.flight_id == id) return &project;
  for (ProjectFlight& f : project.other_flights)
    if (f.flight_id == id) return &f;
  return nullptr;
}

}  // namespace

bool IsFlightDate(const std::string& date) {
  if (date.size() != 10 || date[4] != '-' || date[7] != '-') return false;
  const auto number = [&](std::size_t at, std::size_t length, int& out) {
    for (std::size_t i = at; i < at + length; ++i)
      if (date[i] < '0' || date[i] > '9') return false;
    return std::from_chars(date.data() + at, date.data() + at + length, out).ec == std::errc();
  };
  int y = 0, m = 0, d = 0;
  if (!number(0, 4, y) || !number(5, 2, m) || !number(8, 2, d)) return false;
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (m < 1 || m > 12 || d < 1) return false;
  return d <= kDays[m - 1] + (m == 2 && LeapYear(y) ? 1 : 0);
}

std::vector<FlightSummary> ListFlights(const ProjectData& project) {
  std::vector<FlightSummary> list;
  const auto add = [&](const ProjectFlight& f) {
    list.push_back({f.flight_id, f.date, static_cast<int>(f.map.keyframes.size()), f.registered});
  };
  add(project);
  for (const ProjectFlight& f : project.other_flights) add(f);
  std::sort(list.begin(), list.end(), ListedBefore);
  return list;
}

Result<std::int64_t> FindFlight(const std::vector<FlightSummary>& flights,
                                const std::string& selector) {
  std::int64_t id = -1;
  if (flights.empty()) {
  } else if (selector.empty() || selector == "latest") {
    id = flights.back().flight_id;
  } else if (IsFlightDate(selector)) {
    for (const FlightSummary& f : flights)
      if (f.date == selector) id = f.flight_id;
  } else {
    std::int64_t n = 0;
    const auto [end, ec] = std::from_chars(selector.data(), selector.data() + selector.size(), n);
    if (ec == std::errc() && end == selector.data() + selector.size()) id = n;
  }
  for (const FlightSummary& f : flights)
    if (id >= 0 && f.flight_id == id) return id;
  return Error{"no flight '" + selector + "' (a date YYYY-MM-DD, a flight number or 'latest'); " +
               "the project's flights: " + Listing(flights)};
}

Status SelectFlight(ProjectData& project, const std::string& selector) {
  const Result<std::int64_t> id = FindFlight(ListFlights(project), selector);
  if (!id) return id.error();
  ProjectFlight* chosen = FlightWithId(project, *id);
  if (chosen != &project) std::swap(static_cast<ProjectFlight&>(project), *chosen);
  std::sort(
      project.other_flights.begin(), project.other_flights.end(),
      [](const ProjectFlight& a, const ProjectFlight& b) { return a.flight_id < b.flight_id; });
  return Ok{};
}

Status AddFlight(ProjectData& project, ProjectFlight flight) {
  if (!IsFlightDate(flight.date))
    return Error{"flight date '" + flight.date + "' is not a date YYYY-MM-DD"};
  std::int64_t next_id = project.flight_id + 1;
  for (const FlightSummary& f : ListFlights(project)) {
    if (f.date == flight.date)
      return Error{"the project already has a flight on " + flight.date + " (flight " +
                   std::to_string(f.flight_id) + "); give another date"};
    next_id = std::max(next_id, f.flight_id + 1);
  }
  flight.flight_id = next_id;
  project.other_flights.push_back(std::move(static_cast<ProjectFlight&>(project)));
  static_cast<ProjectFlight&>(project) = std::move(flight);
  return Ok{};
}

}  // namespace plumbline
