// The obstacle stop (control/obstacle_guard.hpp through the safety supervisor) and the simulator's
// collision ground truth (hal_sim/world/collision_monitor.hpp) that judges it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "control/obstacle_guard.hpp"
#include "control/safety_supervisor.hpp"
#include "hal_sim/world/collision_monitor.hpp"
#include "tests/support/config_error.hpp"

using namespace robot;

namespace {
constexpr hal::timestamp_ns kT = 10 * hal::kNsPerS;

control::ObstacleStopParams enabled_params() {
  control::ObstacleStopParams p;
  p.enabled = true;
  p.stop_distance_m = 0.5;
  p.decel_mps2 = 0.5;
  p.timeout_s = 1.0;
  p.blind_speed_mps = 0.15;
  return p;
}

control::ObstacleAhead report(bool found, double clearance, hal::timestamp_ns t = kT, bool healthy = true) {
  control::ObstacleAhead a;
  a.timestamp_ns = t;
  a.found = found;
  a.healthy = healthy;
  a.clearance_m = clearance;
  return a;
}
}  // namespace

TEST(ObstacleGuard, BrakingProfileToTheStopDistance) {
  control::ObstacleGuard g;
  g.configure({});
  g.on_report(report(true, 0.1));
  EXPECT_TRUE(std::isinf(g.evaluate(kT).speed_cap_mps)) << "disabled: no cap";

  g.configure(enabled_params());
  g.on_report(report(false, 0));
  EXPECT_TRUE(std::isinf(g.evaluate(kT).speed_cap_mps)) << "a clear corridor: no cap";
  g.on_report(report(true, 2.5));
  EXPECT_NEAR(g.evaluate(kT).speed_cap_mps, std::sqrt(2 * 0.5 * 2.0), 1e-12);
  g.on_report(report(true, 0.9));
  EXPECT_NEAR(g.evaluate(kT).speed_cap_mps, std::sqrt(2 * 0.5 * 0.4), 1e-12);
  g.on_report(report(true, 0.45));
  EXPECT_EQ(g.evaluate(kT).speed_cap_mps, 0.0);
  EXPECT_TRUE(g.evaluate(kT).stopping);
}

TEST(ObstacleGuard, BlindForLongItStopsUntilTheEstimatorSeesAgain) {
  // A featureless scene: every report unhealthy. Creeping at the blind cap, the robot reached and
  // pushed a box it never saw (found by a hostile test); after blind_stop_after_s it stops.
  control::ObstacleGuard g;
  g.configure(enabled_params());
  for (int i = 0; i <= 30; ++i) {
    const hal::timestamp_ns t = kT + i * hal::kNsPerS / 10;
    g.on_report(report(false, 0, t, /*healthy=*/false));
    const control::ObstacleGuardState s = g.evaluate(t);
    EXPECT_TRUE(s.blind);
    EXPECT_FALSE(s.blind_stop) << i;
    EXPECT_EQ(s.speed_cap_mps, 0.15) << i;
  }
  const hal::timestamp_ns later = kT + 31 * hal::kNsPerS / 10;
  g.on_report(report(false, 0, later, false));
  EXPECT_TRUE(g.evaluate(later).blind_stop);
  EXPECT_EQ(g.evaluate(later).speed_cap_mps, 0.0);
  EXPECT_TRUE(g.evaluate(later).stopping);
  // Seeing again (a healthy report with a clear corridor): free, and the blind clock starts afresh.
  g.on_report(report(false, 0, later + 1, true));
  EXPECT_FALSE(g.evaluate(later + 1).blind);
  EXPECT_TRUE(std::isinf(g.evaluate(later + 1).speed_cap_mps));
  g.on_report(report(false, 0, later + 2, false));
  EXPECT_EQ(g.evaluate(later + 2).speed_cap_mps, 0.15);
}

TEST(ObstacleGuard, NotSeeingIsNotSeeingNothing) {
  control::ObstacleGuard g;
  g.configure(enabled_params());
  EXPECT_TRUE(g.evaluate(kT).blind) << "no report yet";
  EXPECT_EQ(g.evaluate(kT).speed_cap_mps, 0.15);
  g.on_report(report(false, 0, kT));
  EXPECT_FALSE(g.evaluate(kT + hal::kNsPerS / 2).blind);
  EXPECT_TRUE(g.evaluate(kT + 2 * hal::kNsPerS).blind) << "stale";
  g.on_report(report(false, 0, kT, /*healthy=*/false));
  EXPECT_TRUE(g.evaluate(kT).blind) << "unhealthy estimator";
  g.on_report(report(true, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(g.evaluate(kT).blind) << "NaN clearance";
  g.on_report(report(true, 0.2, kT + 30 * hal::kNsPerS));
  EXPECT_TRUE(g.evaluate(kT).blind) << "stamped in the future";
  // A fresh obstacle inside the stop distance still stops, blind cap or not.
  g.on_report(report(true, 0.3, kT, /*healthy=*/true));
  EXPECT_EQ(g.evaluate(kT).speed_cap_mps, 0.0);
}

TEST(ObstacleGuard, SupervisorStopsForwardMotionOnlyAndCountsStops) {
  control::SafetyLimits l;
  l.obstacle = enabled_params();
  control::SafetySupervisor s;
  s.configure(l);
  s.on_obstacle(report(true, 0.4));
  s.on_command({0.5, 0.3}, kT);
  control::SafetyOutput out = s.step(kT, false, false);
  EXPECT_TRUE(out.enable);
  EXPECT_EQ(out.command.linear_mps, 0.0);
  EXPECT_EQ(out.command.angular_radps, 0.3) << "turning away stays possible";
  EXPECT_TRUE(out.obstacle_limited);
  s.step(kT, false, false);
  EXPECT_EQ(s.counters().obstacle_stops, 1u) << "one stop, however many cycles it lasts";
  s.on_command({-0.2, 0}, kT);
  out = s.step(kT, false, false);
  EXPECT_EQ(out.command.linear_mps, -0.2) << "backing off is not limited";
  s.on_obstacle(report(true, 3.0));
  s.on_command({0.5, 0}, kT);
  out = s.step(kT, false, false);
  EXPECT_EQ(out.command.linear_mps, 0.5);
  EXPECT_NEAR(s.counters().obstacle_min_clearance_m, 0.4, 1e-12);
}

TEST(CollisionMonitor, ClearanceToWallsBoxesMoversAndPeople) {
  EXPECT_NEAR(sim::segment_distance(0, 1, -1, 0, 1, 0), 1.0, 1e-12);
  EXPECT_NEAR(sim::segment_distance(3, 0, -1, 0, 1, 0), 2.0, 1e-12);
  EXPECT_NEAR(sim::rectangle_distance(2, 0, 0, 0, 0.5, 0.5, 0), 1.5, 1e-12);
  EXPECT_NEAR(sim::rectangle_distance(0, 0, 0, 0, 0.5, 0.25, 0), -0.25, 1e-12);
  EXPECT_NEAR(sim::rectangle_distance(0, 2, 0, 0, 0.5, 0.25, M_PI / 2), 1.5, 1e-12) << "yaw turns the long side";

  sim::WorldSpec w;
  w.walls.push_back({{-5, 2}, {5, 2}, 2.5, ""});
  sim::BoxSpec box;
  box.centre_m = {3, 0, 0.3};
  box.size_m = {0.4, 0.4, 0.6};
  w.boxes.push_back(box);
  sim::BoxSpec shelf = box;  // hanging above the robot: not in its way
  shelf.centre_m = {0, 0, 1.8};
  w.boxes.push_back(shelf);
  sim::SimContext ctx;
  sim::CollisionParams p;
  p.footprint_radius_m = 0.3;
  sim::CollisionMonitor m(w, ctx, p);
  int kind = 0;
  std::size_t index = 9;
  EXPECT_NEAR(m.clearance(0, 0, 0, kind, index), 2.0 - 0.3, 1e-12);
  EXPECT_NEAR(m.clearance(2.5, 0, 0, kind, index), 0.3 - 0.3, 1e-12);
  EXPECT_EQ(index, 0u);

  // Driving into the box and out again is one contact, with the time spent touching.
  sim::GroundTruth gt;
  for (int i = 0; i <= 300; ++i) {
    const hal::timestamp_ns t = i * 10 * hal::kNsPerMs;
    gt.pose.x_m = i <= 150 ? 0.02 * i : 0.02 * (300 - i);  // to x = 3 m and back
    m.sim_step(t, gt);
  }
  EXPECT_EQ(m.stats().contacts, 1u);
  EXPECT_LT(m.stats().min_clearance_m, -0.4);
  EXPECT_NEAR(m.stats().contact_s, 0.5, 0.02);
  EXPECT_STREQ(m.stats().first_contact_with, "box 0");
  EXPECT_NEAR(m.stats().first_contact_s, 2.5 / 0.02 * 0.01 + 0.01, 0.011);
}

TEST(ObstacleStopConfig, KeysHaveRanges) {
  const std::string path = testing::TempDir() + "/obstacle_stop_robot.yaml";
  std::ifstream in(ROBOT_SOURCE_DIR "/app/config/sim.yaml");
  const std::string base((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto with = [&](const std::string& extra) {
    std::ofstream(path) << base << "\n" << extra << "\n";
    return test::config_error_of(path);
  };
  EXPECT_EQ(with("obstacle_stop: {enabled: true, stop_distance_m: 0.6, decel_mps2: 0.4, timeout_s: 0.5, blind_speed_mps: 0.1}\nsteering: {timeout_s: 0.3}"), "");
  EXPECT_NE(with("obstacle_stop: {stop_distance_m: -1}").find("stop_distance_m"), std::string::npos);
  EXPECT_NE(with("obstacle_stop: {stop_distanse_m: 0.5}").find("stop_distanse_m"), std::string::npos);
  EXPECT_NE(with("steering: {timeout_s: 0}").find("timeout_s"), std::string::npos);
  std::string bad_base = base;
  const std::string key = "max_wheel_rate_radps: 12.0";
  ASSERT_NE(bad_base.find(key), std::string::npos);
  bad_base.replace(bad_base.find(key), key.size(), key + "\n  footprint_radius_m: 0");
  std::ofstream(path) << bad_base;
  EXPECT_NE(test::config_error_of(path).find("footprint_radius_m"), std::string::npos);
}
