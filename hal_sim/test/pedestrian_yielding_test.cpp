// Pedestrians who wait for the robot, and the collision monitor that must still count what the
// robot does: a person crossing towards a robot that stands in the way stops short and walks on
// once it has gone; the same crossing with yielding off is a contact; a robot that drives into a
// standing person, or catches up a person walking away from it, is a contact with yielding on.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "hal_sim/world/collision_monitor.hpp"
#include "hal_sim/world/pedestrian_yielding.hpp"

using namespace robot;

namespace {

// One person and the robot moved by hand (pose and speeds as the physics would report them), the
// yielding and the contact check stepped at 1 kHz in the order robotd steps them.
struct Street {
  sim::WorldSpec spec;
  std::unique_ptr<sim::Actors> actors;
  sim::SimContext ctx;
  std::unique_ptr<sim::PedestrianYielding> yielding;
  std::unique_ptr<sim::CollisionMonitor> monitor;

  explicit Street(sim::PersonSpec person) {
    sim::TextureSpec shirt;
    shirt.name = person.texture = "shirt";
    spec.textures.push_back(shirt);
    spec.people.push_back(person);
    actors = std::make_unique<sim::Actors>(spec);
    ctx.actors = actors.get();
    yielding = std::make_unique<sim::PedestrianYielding>(*actors, ctx, sim::YieldParams{});
    monitor = std::make_unique<sim::CollisionMonitor>(spec, ctx, sim::CollisionParams{});
  }
  // Runs to `end_s`; robot(t) gives the robot's truth at scenario time t.
  void run(double end_s, const std::function<sim::GroundTruth(double)>& robot) {
    for (hal::timestamp_ns t = 0; t <= hal::from_seconds(end_s); t += 1'000'000) {
      const sim::GroundTruth g = robot(hal::to_seconds(t));
      yielding->sim_step(t, g);
      monitor->sim_step(t, g);
    }
  }
};

sim::GroundTruth robot_at(double x, double y, double v = 0) {
  sim::GroundTruth g;
  g.pose.x_m = x;
  g.pose.y_m = y;
  g.linear_mps = v;  // heading +x
  return g;
}

// Walks from 4 m to the right of the robot's line across it (y from -4 to 4 along x = 0) at 1 m/s.
sim::PersonSpec crossing_person(bool yields) {
  sim::PersonSpec p;
  p.speed_mps = 1.0;
  p.path = {{0.0, -4.0, 0.0}, {0.0, 4.0, 0.0}};
  p.yields_to_robot = yields;
  return p;
}

// The robot stands on the person's path until 8 s, then drives off along +x at 0.5 m/s.
sim::GroundTruth standing_then_leaving(double t) { return t < 8.0 ? robot_at(0, 0) : robot_at(0.5 * (t - 8.0), 0, 0.5); }

}  // namespace

TEST(PedestrianYielding, ACrossingPersonWaitsForTheRobotInTheWayThenWalksOn) {
  Street s(crossing_person(true));
  s.run(7.0, standing_then_leaving);
  // Stopped short of the robot with their personal space kept (footprint 0.3 + body 0.22 + 0.5).
  const sim::PersonState waiting = s.actors->person(0, 7.0);
  EXPECT_TRUE(waiting.waiting);
  EXPECT_FALSE(waiting.walking);
  // A stride (0.5 s) short of their personal space: 1.02 + 0.5 m from the robot.
  EXPECT_NEAR(waiting.y_m, -1.52, 0.03) << "they walk up to the robot in the way, they do not stop across the room";
  s.run(20.0, standing_then_leaving);
  EXPECT_EQ(s.monitor->stats().contacts, 0u);
  EXPECT_GT(s.monitor->stats().min_clearance_m, 0.4);
  EXPECT_EQ(s.yielding->stats().waits, 1u);
  // Walked on once the robot had gone, and finished the crossing later than the script's 8 s.
  EXPECT_GT(s.yielding->stats().wait_s, 3.0);
  const sim::PersonState done = s.actors->person(0, 20.0);
  EXPECT_DOUBLE_EQ(done.y_m, 4.0);
  EXPECT_LT(s.actors->person(0, 10.0).y_m, s.actors->scripted(0, 10.0).y_m) << "the wait delays the walk";
  // Every reader after the run sees the same past: the wait is in the record, not in a live state.
  EXPECT_DOUBLE_EQ(s.actors->person(0, 7.0).y_m, waiting.y_m);
}

TEST(PedestrianYielding, TheSameCrossingWithYieldingOffIsAContact) {
  Street s(crossing_person(false));
  s.run(20.0, standing_then_leaving);
  EXPECT_EQ(s.yielding->stats().waits, 0u);
  EXPECT_EQ(s.monitor->stats().contacts, 1u);
  EXPECT_STREQ(s.monitor->stats().first_contact_with, "person 0");
  // Contact when their body (0.22 m) reaches the footprint (0.3 m): 4 - 0.52 m walked at 1 m/s.
  EXPECT_NEAR(s.monitor->stats().first_contact_s, 3.48, 0.01);
}

TEST(PedestrianYielding, ARobotDrivingIntoAStandingPersonIsStillAContact) {
  // The person stands at (3, 0) throughout; the robot drives at them along +x at 0.5 m/s.
  sim::PersonSpec p;
  p.path = {{3.0, 0.0, 1000.0}, {3.0, 1.0, 0.0}};
  ASSERT_TRUE(p.yields_to_robot);
  Street s(p);
  s.run(10.0, [](double t) { return robot_at(0.5 * t, 0, 0.5); });
  EXPECT_EQ(s.yielding->stats().waits, 0u) << "someone standing has nothing to wait for";
  EXPECT_EQ(s.monitor->stats().contacts, 1u);
  EXPECT_STREQ(s.monitor->stats().first_contact_with, "person 0");
  EXPECT_NEAR(s.monitor->stats().first_contact_s, (3.0 - 0.52) / 0.5, 0.02);
}

TEST(PedestrianYielding, ARobotCatchingUpAPersonWalkingAwayIsStillAContact) {
  // The person walks away along +x at 0.4 m/s from 2 m ahead; the robot follows at 0.8 m/s. They
  // do not see it behind them (and standing would bring it sooner): they walk on and are run into.
  sim::PersonSpec p;
  p.speed_mps = 0.4;
  p.path = {{2.0, 0.0, 0.0}, {20.0, 0.0, 0.0}};
  Street s(p);
  s.run(10.0, [](double t) { return robot_at(0.8 * t, 0, 0.8); });
  EXPECT_EQ(s.yielding->stats().waits, 0u);
  EXPECT_EQ(s.monitor->stats().contacts, 1u);
  EXPECT_NEAR(s.monitor->stats().first_contact_s, (2.0 - 0.52) / 0.4, 0.02) << "they walked on until the robot reached them";
}
