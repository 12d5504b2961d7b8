// The collision monitor's stopping distance: where the robot came to rest after driving, the free
// run of its footprint ahead along its heading -- the gap to what it stopped for, not to a box it
// passed at the side.
#include <gtest/gtest.h>

#include "hal_sim/world/collision_monitor.hpp"

using namespace robot;

namespace {

sim::GroundTruth robot_at(double x, double y, double yaw, double v) {
  sim::GroundTruth g;
  g.pose.x_m = x;
  g.pose.y_m = y;
  g.pose.yaw_rad = yaw;
  g.linear_mps = v;
  return g;
}

sim::WorldSpec two_boxes() {
  sim::WorldSpec w;
  sim::TextureSpec t;
  t.name = "t";
  w.textures.push_back(t);
  sim::BoxSpec ahead;  // its near face at x = 4.75
  ahead.centre_m = {5.0, 0.0, 0.3};
  ahead.size_m = {0.5, 0.6, 0.6};
  ahead.texture = "t";
  // Beside the halt, 0.2 m from the footprint: nearer than the box ahead, so a plain clearance at
  // the halt would name it (0.2 m) instead of the 0.45 m left to the box the robot stopped for.
  sim::BoxSpec beside = ahead;
  beside.centre_m = {4.0, 0.8, 0.3};
  w.boxes = {ahead, beside};
  return w;
}

// Drives along +x at 0.5 m/s from x = 0 and halts at `stop_x`, stepped at 1 kHz.
sim::CollisionStats drive_and_halt(double stop_x) {
  const sim::WorldSpec w = two_boxes();
  sim::SimContext ctx;
  sim::CollisionMonitor m(w, ctx, sim::CollisionParams{});
  double x = 0;
  for (hal::timestamp_ns t = 0; t <= hal::from_seconds(20); t += 1'000'000) {
    const double v = x < stop_x ? 0.5 : 0.0;
    m.sim_step(t, robot_at(x, 0, 0, v));
    x += v * 1e-3;
  }
  return m.stats();
}

TEST(HaltGap, AHaltIsMeasuredAgainstWhatLiesAheadNotWhatWasPassed) {
  const sim::CollisionStats st = drive_and_halt(4.0);  // footprint 0.3: 0.45 m short of the box's face
  EXPECT_EQ(st.halts, 1u);
  EXPECT_NEAR(st.last_gap_ahead_at_halt_m, 0.45, 0.005);
  EXPECT_NEAR(st.min_gap_ahead_at_halt_m, 0.45, 0.005);
  EXPECT_STREQ(st.last_halt_facing, "box 0");
  EXPECT_NEAR(st.min_clearance_m, 0.2, 0.005);  // the box beside is nearer
  EXPECT_EQ(st.contacts, 0u);
}

TEST(HaltGap, ARobotThatNeverDroveHasNoHaltAndOneFacingNothingHasNoGap) {
  const sim::WorldSpec w = two_boxes();
  sim::SimContext ctx;
  sim::CollisionMonitor still(w, ctx, sim::CollisionParams{});
  for (hal::timestamp_ns t = 0; t <= hal::from_seconds(2); t += 1'000'000) still.sim_step(t, robot_at(0, 0, 0, 0));
  EXPECT_EQ(still.stats().halts, 0u);
  // Halted facing away from both boxes, into open space.
  sim::CollisionMonitor away(w, ctx, sim::CollisionParams{});
  away.sim_step(0, robot_at(0, 0, M_PI, 0.5));
  away.sim_step(hal::from_seconds(0.1), robot_at(-0.05, 0, M_PI, 0.0));
  EXPECT_EQ(away.stats().halts, 1u);
  EXPECT_EQ(away.stats().last_gap_ahead_at_halt_m, -1);
  EXPECT_STREQ(away.stats().last_halt_facing, "nothing");
}

}  // namespace
