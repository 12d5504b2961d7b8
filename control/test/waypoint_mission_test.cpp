#include "control/waypoint_mission.hpp"

#include <gtest/gtest.h>

using namespace robot::control;

TEST(WaypointMission, PassesIntermediatePointsLooselyAndTheLastTightly) {
  WaypointMission m;
  m.configure({{1, 0}, {1, 1}}, MissionParams{0.3, 0.05});
  EXPECT_TRUE(m.step({0, 0, 0}));
  EXPECT_DOUBLE_EQ(m.goal().x_m, 1.0);
  EXPECT_TRUE(m.step({0.8, 0, 0}));  // within 0.3 of the first: on to the second
  EXPECT_DOUBLE_EQ(m.goal().y_m, 1.0);
  EXPECT_TRUE(m.final_goal());
  EXPECT_TRUE(m.step({1, 0.9, 0}));  // 0.1 from the final goal is not yet there
  EXPECT_FALSE(m.step({1, 0.97, 0}));
  EXPECT_TRUE(m.done());
  EXPECT_EQ(m.reached(), 2u);
}

TEST(WaypointMission, EmptyMissionIsDone) {
  WaypointMission m;
  m.configure({}, MissionParams{});
  EXPECT_TRUE(m.done());
  EXPECT_FALSE(m.step({0, 0, 0}));
}
