#include "plumbline/metric/window_history.hpp"

#include <cmath>

#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline {

std::vector<WindowChange> WindowChanges(const std::vector<FlightWindowStates>& flights,
                                        std::size_t window, double tolerance_m) {
  std::vector<WindowChange> changes;
  const WindowState* last = nullptr;           // the last flight that saw it
  const WindowState* last_measured = nullptr;  // the last flight that measured it
  for (const FlightWindowStates& f : flights) {
    if (window >= f.states.size()) continue;
    const WindowState& s = f.states[window];
    if (s.state == "not seen") continue;  // no evidence either way: compared with the next seen
    if (last) {
      const bool sized = last_measured && s.measured &&
                         (std::abs(s.width_m - last_measured->width_m) > tolerance_m ||
                          std::abs(s.height_m - last_measured->height_m) > tolerance_m);
      if (s.state != last->state || sized) {
        WindowChange c;
        c.window = window;
        c.element = s.element;
        c.guid = s.guid;
        c.flight_id = f.flight.flight_id;
        c.date = f.flight.date;
        c.from = last->state;
        c.to = s.state;
        c.keyframe = s.keyframe;
        c.image = s.image;
        c.sized = sized;
        if (sized) {
          c.width_change_m = s.width_m - last_measured->width_m;
          c.height_change_m = s.height_m - last_measured->height_m;
        }
        changes.push_back(std::move(c));
      }
    }
    last = &s;
    if (s.measured) last_measured = &s;
  }
  return changes;
}

std::vector<WindowChange> AllWindowChanges(const std::vector<FlightWindowStates>& flights,
                                           double tolerance_m) {
  std::vector<WindowChange> out;
  if (flights.empty()) return out;
  for (std::size_t w = 0; w < flights.front().states.size(); ++w)
    for (WindowChange& c : WindowChanges(flights, w, tolerance_m)) out.push_back(std::move(c));
  return out;
}

Result<std::vector<FlightWindowStates>> StatesOfEveryFlight(const std::filesystem::path& file,
                                                            const ProjectData& project,
                                                            const FlightProgress& progress) {
  std::vector<FlightSummary> registered;
  for (const FlightSummary& f : ListFlights(project))
    if (f.registered) registered.push_back(f);
  if (registered.empty()) return Error{file.string() + ": no registered flight"};
  std::vector<FlightWindowStates> out;
  for (const FlightSummary& f : registered) {
    if (progress) progress(f, static_cast<int>(out.size()), static_cast<int>(registered.size()));
    auto db = SpatialDatabase::Open(file, std::to_string(f.flight_id));
    if (!db) return db.error();
    const InspectionReport inspection = InspectForStates(**db);
    if (!inspection.ok)
      return Error{"flight " + std::to_string(f.flight_id) + ": " + inspection.error};
    out.push_back({f, ClassifyWindowStates(**db, inspection)});
    if (out.back().states.size() != out.front().states.size())
      return Error{"flight " + std::to_string(f.flight_id) + " lists " +
                   std::to_string(out.back().states.size()) + " windows, flight " +
                   std::to_string(out.front().flight.flight_id) + " " +
                   std::to_string(out.front().states.size()) + " (not the same model?)"};
  }
  return out;
}

}  // namespace plumbline
