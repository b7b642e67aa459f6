// The changes between flights (metric/window_history.hpp) on hand-made states: a change is named
// at the first flight that shows it, a flight that does not see the window is passed over, and a
// size change counts only beyond the tolerance.
#include <gtest/gtest.h>

#include "plumbline/metric/window_history.hpp"

namespace plumbline {
namespace {

WindowState State(const std::string& state, double width_m = 0, double height_m = 0) {
  WindowState s;
  s.element = "IfcWindow_W";
  s.guid = "0W";
  s.state = state;
  s.measured = width_m > 0;
  s.width_m = width_m, s.height_m = height_m;
  s.keyframe = static_cast<std::int64_t>(state.size());
  s.image = state + ".jpg";
  return s;
}

std::vector<FlightWindowStates> Flights(const std::vector<std::vector<WindowState>>& columns) {
  std::vector<FlightWindowStates> out;
  for (std::size_t i = 0; i < columns.size(); ++i)
    out.push_back(
        {{static_cast<std::int64_t>(i + 1), "2026-0" + std::to_string(i + 1) + "-01", 10, true},
         columns[i]});
  return out;
}

TEST(WindowHistory, EachChangeIsNamedAtTheFirstFlightThatShowsIt) {
  const auto flights = Flights({{State("opening")},
                                {State("not seen")},
                                {State("frame", 1.2, 1.5)},
                                {State("glazed", 1.2, 1.5)},
                                {State("glazed", 1.21, 1.49)}});
  const std::vector<WindowChange> changes = WindowChanges(flights, 0, 0.05);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].flight_id, 3);  // flight 2 did not see it: compared with flight 1
  EXPECT_EQ(changes[0].date, "2026-03-01");
  EXPECT_EQ(changes[0].from, "opening");
  EXPECT_EQ(changes[0].to, "frame");
  EXPECT_EQ(changes[0].image, "frame.jpg");
  EXPECT_EQ(changes[0].element, "IfcWindow_W");  // the window's element, for the list and a click
  EXPECT_EQ(changes[0].guid, "0W");
  EXPECT_FALSE(changes[0].sized);
  EXPECT_EQ(changes[1].flight_id, 4);
  EXPECT_EQ(changes[1].to, "glazed");  // 1 cm at flight 5 is within the tolerance
}

TEST(WindowHistory, AWiderWindowIsASizeChangeWithItsWidth) {
  const auto flights = Flights({{State("glazed", 1.2, 1.5), State("opening")},
                                {State("glazed", 1.45, 1.5), State("opening")}});
  const std::vector<WindowChange> changes = AllWindowChanges(flights, 0.05);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].window, 0u);
  EXPECT_TRUE(changes[0].sized);
  EXPECT_EQ(changes[0].from, "glazed");
  EXPECT_EQ(changes[0].to, "glazed");
  EXPECT_NEAR(changes[0].width_change_m, 0.25, 1e-12);
  EXPECT_NEAR(changes[0].height_change_m, 0, 1e-12);
}

// Glazed, then an empty frame that is not measured, then glazed wider: the width against the last
// measured one.
TEST(WindowHistory, ASizeIsComparedWithTheLastFlightThatMeasuredIt) {
  WindowState empty_frame = State("frame");
  const auto flights =
      Flights({{State("glazed", 1.2, 1.5)}, {empty_frame}, {State("glazed", 1.45, 1.5)}});
  const std::vector<WindowChange> changes = WindowChanges(flights, 0, 0.05);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_FALSE(changes[0].sized);
  EXPECT_EQ(changes[1].flight_id, 3);
  EXPECT_EQ(changes[1].from, "frame");
  EXPECT_TRUE(changes[1].sized);
  EXPECT_NEAR(changes[1].width_change_m, 0.25, 1e-12);
}

TEST(WindowHistory, AWindowNeverSeenOrAlwaysTheSameHasNoChanges) {
  const auto flights =
      Flights({{State("not seen"), State("frame")}, {State("not seen"), State("frame")}});
  EXPECT_TRUE(AllWindowChanges(flights, 0.05).empty());
  EXPECT_TRUE(AllWindowChanges({}, 0.05).empty());
}

}  // namespace
}  // namespace plumbline
