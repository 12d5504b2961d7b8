#include "hal_sim/sim_base_device.hpp"

#include <gtest/gtest.h>

using namespace robot;

namespace {
hal::BaseCommand drive(std::uint32_t seq, hal::timestamp_ns t, double rate) {
  hal::BaseCommand c;
  c.timestamp_ns = t;
  c.sequence = seq;
  c.wheel_rate_radps[0] = c.wheel_rate_radps[1] = rate;
  c.enable = true;
  return c;
}
}  // namespace

TEST(SimBaseDevice, FollowsTheLifecycle) {
  sim::SimBaseDevice d(sim::SimBaseParams{});
  hal::WheelState ws;
  EXPECT_EQ(d.read(ws), hal::Status::NotConfigured);
  EXPECT_EQ(d.activate(), hal::Status::NotConfigured);
  EXPECT_EQ(d.configure(), hal::Status::Ok);
  EXPECT_EQ(d.write(drive(1, 0, 1)), hal::Status::NotConfigured);
  EXPECT_EQ(d.activate(), hal::Status::Ok);
  EXPECT_EQ(d.read(ws), hal::Status::NoData);
  d.physics_step(hal::kNsPerMs, 0.001);
  EXPECT_EQ(d.read(ws), hal::Status::Ok);
  EXPECT_EQ(d.read(ws), hal::Status::NoData);  // nothing new
}

TEST(SimBaseDevice, StopsOnItsOwnWhenCommandsStop) {
  sim::SimBaseParams p;
  p.drive_timeout_s = 0.1;
  p.model.wheel_slip_std = 0;
  sim::SimBaseDevice d(p);
  ASSERT_EQ(d.configure(), hal::Status::Ok);
  ASSERT_EQ(d.activate(), hal::Status::Ok);
  hal::timestamp_ns t = 0;
  for (std::uint32_t i = 1; i <= 500; ++i) {  // 0.5 s of commands
    t += hal::kNsPerMs;
    if (i % 10 == 0) d.write(drive(i, t, 5.0));
    d.physics_step(t, 0.001);
  }
  EXPECT_GT(d.truth().wheel_rate_radps[0], 4.0);
  for (int i = 0; i < 1000; ++i) {  // a second of silence
    t += hal::kNsPerMs;
    d.physics_step(t, 0.001);
  }
  EXPECT_NEAR(d.truth().wheel_rate_radps[0], 0.0, 1e-6);
  EXPECT_EQ(d.counters()[static_cast<int>(sim::SimBaseDevice::Counter::DriveTimeouts)].get(), 1u);
}

TEST(SimBaseDevice, DisabledCommandMeansNoMotion) {
  sim::SimBaseDevice d(sim::SimBaseParams{});
  ASSERT_EQ(d.configure(), hal::Status::Ok);
  ASSERT_EQ(d.activate(), hal::Status::Ok);
  hal::BaseCommand c = drive(1, 0, 8.0);
  c.enable = false;
  hal::timestamp_ns t = 0;
  for (int i = 0; i < 300; ++i) {
    t += hal::kNsPerMs;
    c.sequence++;
    d.write(c);
    d.physics_step(t, 0.001);
  }
  EXPECT_EQ(d.truth().distance_m, 0.0);
}
