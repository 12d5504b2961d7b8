// The simulated IMU samples on the physics thread at its own rate: each sample is stamped at the
// physics instant whose truth it measures, so its rate times its interval is the true turn, also
// when the physics thread ran late and skipped periods (as it does on a loaded robot PC).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hal_sim/sensors/sim_imu.hpp"

namespace hal = robot::hal;
namespace sim = robot::sim;

TEST(SimImuClock, OneSamplePerPeriodFromThePhysicsStepsWhoseTurnSumsToTheTrueTurn) {
  sim::ImuSpec s;
  s.enabled = true;
  s.rate_hz = 100;
  s.gyro_noise_density = s.accel_noise_density = 0;
  s.gyro_bias_initial = s.gyro_bias_walk = s.accel_bias_walk = 0;
  sim::SimImu imu(s, 1);
  ASSERT_EQ(imu.configure(), hal::Status::Ok);
  ASSERT_EQ(imu.activate(), hal::Status::Ok);
  auto yaw = [](double t) { return 0.8 * t * t; };  // a turn speeding up
  // Physics at 1 kHz for 2 s, late by 7 ms around every 300th step (those steps are skipped).
  std::vector<hal::timestamp_ns> steps;
  for (int k = 0; k <= 2000; ++k)
    if (k % 300 < 293 || k % 300 == 299) steps.push_back(static_cast<hal::timestamp_ns>(k) * hal::kNsPerMs);
  for (const hal::timestamp_ns t : steps) {
    sim::GroundTruth g;
    g.timestamp_ns = t;
    g.pose.yaw_rad = std::remainder(yaw(hal::to_seconds(t)), 2 * M_PI);
    g.angular_radps = 1.6 * hal::to_seconds(t);
    imu.sim_step(t, g);
  }
  std::vector<hal::ImuSample> out;
  for (hal::ImuSample smp; imu.read(smp) == hal::Status::Ok;) out.push_back(smp);
  ASSERT_GE(out.size(), 190u);
  ASSERT_LE(out.size(), 201u);
  double turn = 0;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const double dt = hal::to_seconds(out[i].timestamp_ns - out[i - 1].timestamp_ns);
    ASSERT_GT(dt, 0.0) << "a skipped stretch must not produce a burst of samples of one truth";
    ASSERT_LE(dt, 0.0171);
    turn += out[i].rate_of_turn_radps[2] * dt;
  }
  const double expected = yaw(hal::to_seconds(out.back().timestamp_ns)) - yaw(hal::to_seconds(out.front().timestamp_ns));
  EXPECT_NEAR(turn, expected, 1e-9);
}
