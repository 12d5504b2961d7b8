// The MTi power-cycled under the driver after an hour of (simulated) uptime, the ways a real one
// comes back: (a) silent longer than the data timeout, so the driver times out and reconfigures;
// (b) back within the data timeout with its WakeUp lost on the line, measuring by itself with its
// stored configuration, so the driver only sees SampleTimeFine (and the packet counter) jump
// back; (c) back within the data timeout and its WakeUp heard: the driver acknowledges it (the
// device stays in config) and sets it up again. Every stamp stays on the robot clock, strictly
// increasing and close to its arrival, and the robot's planar EKF, which ignores an IMU sample
// that is not after its time, keeps advancing. Before the fix the post-cycle samples were stamped
// an hour in the past and the filter stood still.
#include <gtest/gtest.h>

#include <climits>
#include <cstdlib>

#include "drivers/xsens/test/mti_rig.hpp"
#include "estimation/filters/planar_velocity_ekf.hpp"

using namespace robot;

namespace {
using C = drivers::xsens::XsensMti::Counter;
using S = drivers::xsens::XsensMti::State;

// The twin takes each sample on its own clock and sends it at the next simulation step: a sample
// is at most one step old when it arrives (100 ms steps for the hour, 1 ms after the cycle).
constexpr hal::duration_ns kNearArrival = 3 * hal::kNsPerMs;
constexpr hal::duration_ns kHourStep = 100 * hal::kNsPerMs;

struct StampCheck {
  hal::duration_ns near = kNearArrival;
  hal::timestamp_ns last = INT64_MIN;
  std::uint64_t samples = 0, not_increasing = 0, far_from_arrival = 0;
  void operator()(const hal::ImuSample& s, hal::timestamp_ns rx) {
    ++samples;
    if (s.timestamp_ns <= last) ++not_increasing;
    if (std::llabs(rx - s.timestamp_ns) > near) ++far_from_arrival;
    last = s.timestamp_ns;
  }
};

// The IMU input of the odometry fusion: prediction at every sample, as TofOdometry::on_imu does.
struct Fusion {
  filters::PlanarVelocityEkf ekf;
  void operator()(const hal::ImuSample& s) {
    if (!ekf.initialised()) ekf.reset(0, 0, 0, s.timestamp_ns);
    ekf.predict(s.rate_of_turn_radps[2], s.acceleration_mps2[0], s.acceleration_mps2[1], s.timestamp_ns);
  }
};

struct PowerCycleRig : test::MtiRig {
  StampCheck before, after;  // samples before and after the power cycle
  StampCheck* current = &before;
  Fusion fusion;

  explicit PowerCycleRig(const test::RigOptions& o) : test::MtiRig(o) {
    before.near = kHourStep + kNearArrival;
    on_sample = [this](const hal::ImuSample& s, hal::timestamp_ns rx) {
      (*current)(s, rx);
      fusion(s);
    };
  }
  // Starts the driver and streams for an hour in 100 ms steps, one sample each (10 Hz, so that
  // the hour of pty traffic takes about a second of wall time); the twin's crystal is 20 ppm
  // slow, so the offset has crept by 72 ms by then.
  void up_for_an_hour() {
    ASSERT_EQ(mti.configure(), hal::Status::Ok);
    ASSERT_EQ(mti.activate(), hal::Status::Ok);
    run(1.0);
    ASSERT_EQ(mti.machine_state(), S::Measuring);
    run(3600.0, 100);
    ASSERT_EQ(mti.machine_state(), S::Measuring);
  }
  void power_cycle(double boot_s, bool lose_wakeup = false) {
    if (lose_wakeup) twin.corrupt_next_checksum();  // the first frame after the boot is the WakeUp
    current = &after;
    after.last = before.last;  // strictly increasing across the cycle too
    twin.power_cycle(clock.now(), boot_s);
  }
};

void expect_stamps_on_the_robot_clock(const PowerCycleRig& r) {
  EXPECT_GT(r.before.samples, 35'990u);  // 10 Hz for an hour
  EXPECT_EQ(r.before.not_increasing, 0u);
  EXPECT_EQ(r.before.far_from_arrival, 0u);
  EXPECT_GT(r.after.samples, 15u) << "samples keep coming after the power cycle";
  EXPECT_EQ(r.after.not_increasing, 0u) << "strictly increasing, across the cycle too";
  EXPECT_EQ(r.after.far_from_arrival, 0u) << "stamped within " << kNearArrival << " ns of arrival";
  EXPECT_NEAR(static_cast<double>(r.last.timestamp_ns), static_cast<double>(r.clock.now()), 101e6);
  // The fusion's filter has followed the IMU to now instead of waiting an hour in the past.
  EXPECT_TRUE(r.fusion.ekf.initialised());
  EXPECT_NEAR(static_cast<double>(r.fusion.ekf.time_ns()), static_cast<double>(r.clock.now()), 101e6);
}
}  // namespace

TEST(XsensMtiPowerCycle, SilentLongerThanTheDataTimeoutTheDriverReconfiguresAndRestartsTheTime) {
  PowerCycleRig r(test::RigOptions{.rate_hz = 10, .data_timeout_s = 0.25});
  r.up_for_an_hour();
  const std::uint64_t timeouts = r.counter(C::Timeouts);
  r.power_cycle(/*boot_s=*/0.8);
  r.run(3.0);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_GT(r.counter(C::Timeouts), timeouts);
  EXPECT_GE(r.counter(C::TimeResets), 1u);
  // The reconfiguration restarted the conversion before any post-cycle sample arrived: nothing
  // had to be caught in the data.
  EXPECT_EQ(r.counter(C::TimeJumps), 0u);
  expect_stamps_on_the_robot_clock(r);
}

TEST(XsensMtiPowerCycle, BackWithinTheDataTimeoutTheDriverSeesTheCounterJumpBackAndRelocks) {
  PowerCycleRig r(test::RigOptions{.rate_hz = 10, .data_timeout_s = 1.0});
  r.up_for_an_hour();
  const std::uint64_t timeouts = r.counter(C::Timeouts), dropped = r.counter(C::DroppedPackets);
  r.power_cycle(/*boot_s=*/0.6, /*lose_wakeup=*/true);
  r.run(3.0);
  EXPECT_EQ(r.twin.wakeups_acked(), 0u);
  EXPECT_EQ(r.counter(C::WakeUps), 0u);
  EXPECT_TRUE(r.twin.measuring());  // by itself: the driver never sent GoToMeasurement again
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_EQ(r.counter(C::Timeouts), timeouts) << "the driver never saw a silence";
  EXPECT_EQ(r.counter(C::TimeJumps), 1u);
  EXPECT_EQ(r.counter(C::TimeResets), 1u);
  EXPECT_EQ(r.counter(C::DroppedPackets), dropped) << "the packet counter's restart is no gap";
  expect_stamps_on_the_robot_clock(r);
}

TEST(XsensMtiPowerCycle, AHeardWakeUpIsAcknowledgedAndTheDeviceSetUpAgain) {
  PowerCycleRig r(test::RigOptions{.rate_hz = 10, .data_timeout_s = 1.0});
  r.up_for_an_hour();
  const std::uint64_t timeouts = r.counter(C::Timeouts);
  r.power_cycle(/*boot_s=*/0.6);
  r.run(3.0);
  EXPECT_EQ(r.counter(C::WakeUps), 1u);
  EXPECT_EQ(r.twin.wakeups_acked(), 1u) << "acknowledged within the device's wake-up window";
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_EQ(r.counter(C::Timeouts), timeouts);
  // The conversion restarted at the WakeUp, before any post-cycle sample: nothing to catch.
  EXPECT_EQ(r.counter(C::TimeJumps), 0u);
  EXPECT_EQ(r.counter(C::TimeResets), 1u);
  expect_stamps_on_the_robot_clock(r);
}
