// Flights in the window without a window (src/app/flight_view.hpp, the flights' script commands):
// the timeline's places by date, the state colours on the model, the changes at a flight.
#include <gtest/gtest.h>

#include "flight_view.hpp"
#include "script.hpp"
#include "script_view.hpp"

namespace plumbline::app {
namespace {

FlightSummary Flight(std::int64_t id, const std::string& date) { return {id, date, 10, true}; }

TEST(FlightView, TheTimelinePlacesFlightsByDay) {
  EXPECT_EQ(DaysOfDate("1970-01-01"), 0);
  EXPECT_EQ(DaysOfDate("2000-03-01") - DaysOfDate("2000-02-28"), 2);  // 2000 was a leap year
  EXPECT_EQ(DaysOfDate("2026-05-11") - DaysOfDate("2026-03-02"), 70);
  const std::vector<float> at = TimelinePositions(
      {Flight(1, "2026-03-02"), Flight(2, "2026-04-06"), Flight(3, "2026-05-11")});
  ASSERT_EQ(at.size(), 3u);
  EXPECT_FLOAT_EQ(at[0], 0.0f);
  EXPECT_FLOAT_EQ(at[1], 0.5f);  // 35 of 70 days
  EXPECT_FLOAT_EQ(at[2], 1.0f);
  // An undated flight (a file from before flights) first, one step; the dated after it.
  const std::vector<float> mixed =
      TimelinePositions({Flight(1, ""), Flight(2, "2026-03-02"), Flight(3, "2026-05-11")});
  EXPECT_FLOAT_EQ(mixed[0], 0.0f);
  EXPECT_FLOAT_EQ(mixed[1], 0.5f);
  EXPECT_FLOAT_EQ(mixed[2], 1.0f);
  EXPECT_EQ(TimelinePositions({Flight(1, "2026-03-02")}), std::vector<float>{0.0f});
}

TEST(FlightView, EachStateHasItsColourAndTheChangesAreThoseAtTheFlight) {
  EXPECT_EQ(StateColor("glazed"), kGlazedRgb);
  EXPECT_EQ(StateColor("frame"), kFrameRgb);
  EXPECT_EQ(StateColor("opening"), kOpeningRgb);
  EXPECT_EQ(StateColor("not seen"), kNotMeasuredRgb);
  auto state = [](const std::string& s) {
    WindowState w;
    w.element = "W";
    w.state = s;
    return w;
  };
  const std::vector<FlightWindowStates> flights = {{Flight(1, "2026-03-02"), {state("opening")}},
                                                   {Flight(2, "2026-04-06"), {state("frame")}},
                                                   {Flight(3, "2026-05-11"), {state("glazed")}}};
  EXPECT_EQ(FlightIndex(flights, 2), 1);
  EXPECT_EQ(FlightIndex(flights, 7), -1);
  const std::vector<WindowChange> at2 = ChangesAtFlight(flights, 2, 0.05);
  ASSERT_EQ(at2.size(), 1u);
  EXPECT_EQ(at2[0].from, "opening");
  EXPECT_EQ(at2[0].to, "frame");
  EXPECT_TRUE(ChangesAtFlight(flights, 1, 0.05).empty());  // nothing before the first
  CadModel cad;
  const std::vector<WindowColour> colours = ColourStates(cad, flights[2].states);
  ASSERT_EQ(colours.size(), 1u);
  EXPECT_EQ(colours[0].element, -1);  // the model lacks it
  EXPECT_EQ(colours[0].rgb, kGlazedRgb);
}

TEST(FlightView, TheFlightsScriptCommandsParse) {
  const Result<std::vector<ScriptCommand>> r = ParseScript(
      "flight 2026-04-06\nflight latest\nwindow_states\nflight_change 2\ntoggle states on\n",
      "s.txt");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 5u);
  EXPECT_EQ((*r)[0].args, std::vector<std::string>{"2026-04-06"});
  EXPECT_EQ((*r)[3].numbers, std::vector<double>{2});
  EXPECT_NE(LayerByName("states"), nullptr);
  EXPECT_FALSE(ParseScript("flight\n", "s.txt").ok());
  EXPECT_FALSE(ParseScript("flight_change\n", "s.txt").ok());
}

}  // namespace
}  // namespace plumbline::app
