#include "flights_dump.hpp"

#include "flight_view.hpp"

namespace plumbline::app {
namespace {

using nlohmann::json;

json States(const FlightsView& f) {
  json out = json::array();
  for (const FlightWindowStates& column : f.states) {
    json windows = json::array();
    for (const WindowState& w : column.states) {
      json j = {{"element", w.element},
                {"state", w.state},
                {"confidence", w.confidence},
                {"keyframe", w.keyframe}};
      if (w.measured) j["width_m"] = w.width_m, j["height_m"] = w.height_m;
      windows.push_back(j);
    }
    out.push_back(
        {{"flight", column.flight.flight_id}, {"date", column.flight.date}, {"windows", windows}});
  }
  return out;
}

}  // namespace

json FlightsJson(const AppState& s) {
  const FlightsView& f = s.flights;
  json flights = json::array();
  const std::vector<float> at = TimelinePositions(f.flights);
  for (std::size_t i = 0; i < f.flights.size(); ++i)
    flights.push_back({{"id", f.flights[i].flight_id},
                       {"date", f.flights[i].date},
                       {"keyframes", f.flights[i].keyframes},
                       {"registered", f.flights[i].registered},
                       {"timeline", at[i]}});
  // The colouring is of the chosen flight's states, in their order.
  const int chosen = FlightIndex(f.states, f.chosen);
  json colours = json::array();
  for (const WindowColour& c : f.colouring)
    colours.push_back({{"element", c.element},
                       {"name", s.db && c.element >= 0 ? s.db->cad().elements[c.element].name : ""},
                       {"state", chosen >= 0 ? f.states[chosen].states[c.window].state : ""},
                       {"rgb", {c.rgb[0], c.rgb[1], c.rgb[2]}}});
  json changes = json::array();
  for (const WindowChange& c : f.changes)
    changes.push_back({{"element", c.element},
                       {"flight", c.flight_id},
                       {"date", c.date},
                       {"from", c.from},
                       {"to", c.to},
                       {"keyframe", c.keyframe},
                       {"image", c.image},
                       {"sized", c.sized},
                       {"width_change_m", c.width_change_m},
                       {"height_change_m", c.height_change_m}});
  json then_and_now = json::array();
  for (const FlightThumbnail& t : f.then_and_now)
    then_and_now.push_back({{"flight", t.flight_id},
                            {"date", t.date},
                            {"keyframe", t.keyframe},
                            {"image", t.image},
                            {"whole", t.whole},
                            {"pixels_per_metre", t.pixels_per_metre},
                            {"state", t.state},
                            {"ready", t.ready},
                            {"error", t.error}});
  return {{"flights", flights},
          {"chosen", f.chosen},
          {"chosen_date", f.chosen_date()},
          {"switching", f.switching},
          {"opening_flights", f.opening_flights},
          {"flights_open", f.flight_dbs.size()},
          {"states_running", f.states_running},
          {"states_done", f.states_done},
          {"states_total", f.states_total},
          {"states", States(f)},
          {"colours", colours},
          {"colour_by_state", s.layers.states},
          {"changes", changes},
          {"then_and_now", then_and_now}};
}

}  // namespace plumbline::app
