// The MTi driver against its byte-level twin on a pty: start-up, streaming, garbage, checksum
// errors, a pause, and an unplug/replug, all without restarting the driver.
#include "drivers/xsens/xsens_mti.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "hal_sim/twins/mti_twin.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {
struct Rig {
  hal::SimClock clock{1'000'000'000};
  std::string link = robot::test::make_temp_dir("mti") + "/ttyMTI";
  sim::MtiTwin twin{link};
  drivers::xsens::XsensMti mti;
  hal::ImuSample truth;
  std::uint64_t samples = 0;

  explicit Rig(bool legacy = false) : mti(params(legacy), clock) {
    truth.rate_of_turn_radps[2] = 0.3;
    truth.acceleration_mps2[2] = 9.81;
  }
  drivers::xsens::MtiParams params(bool legacy) const {
    drivers::xsens::MtiParams p;
    if (legacy) p.protocol = drivers::xsens::MtiParams::Protocol::LegacyMtData;
    p.port = link;
    p.rate_hz = 100;
    p.reopen_interval_s = 0.2;
    return p;
  }
  // Advances simulated time in 1 ms steps, stepping twin and driver like the loops do.
  void run(double seconds) {
    const int steps = static_cast<int>(seconds * 1000);
    for (int i = 0; i < steps; ++i) {
      clock.advance_to(clock.now() + hal::kNsPerMs);
      twin.step(clock.now(), truth);
      mti.poll();
      hal::ImuSample s;
      while (mti.read(s) == hal::Status::Ok) {
        ++samples;
        last = s;
      }
    }
  }
  std::uint64_t counter(drivers::xsens::XsensMti::Counter c) const { return mti.counters()[static_cast<int>(c)].get(); }
  hal::ImuSample last;
};
using C = drivers::xsens::XsensMti::Counter;
using S = drivers::xsens::XsensMti::State;
}  // namespace

TEST(XsensMti, StartsUpAgainstTheTwinAndStreams) {
  Rig r;
  ASSERT_TRUE(r.twin.ok());
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(1.0);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_EQ(r.mti.device_serial(), 0x037003F8u);
  EXPECT_STREQ(r.mti.product_code(), "MTi-300-2A8G4");
  EXPECT_EQ(r.twin.configured_rate_hz(), 100);
  EXPECT_GT(r.samples, 80u);
  EXPECT_NEAR(r.last.rate_of_turn_radps[2], 0.3, 1e-6);
  EXPECT_NEAR(r.last.acceleration_mps2[2], 9.81, 1e-5);
  EXPECT_EQ(r.counter(C::DroppedPackets), 0u);
}

TEST(XsensMti, SurvivesGarbageChecksumErrorsAndAPause) {
  Rig r;
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(1.0);
  ASSERT_EQ(r.mti.machine_state(), S::Measuring);
  const std::uint64_t before = r.samples;
  r.twin.inject_garbage(1000, 5);
  r.twin.corrupt_next_checksum();
  r.run(1.0);
  EXPECT_GE(r.counter(C::ChecksumErrors), 1u);
  EXPECT_GT(r.samples - before, 90u);  // at most the corrupted frame is missing
  EXPECT_EQ(r.counter(C::DroppedPackets), 1u);  // ... and it is counted as a gap in the packet counter
  r.twin.pause_until(r.clock.now() + hal::from_seconds(0.5));
  r.run(2.0);
  EXPECT_GE(r.counter(C::Timeouts), 1u);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);  // reconfigured and streaming again
}

TEST(XsensMti, RecoversFromAnUnplugWithoutARestartOfRobotd) {
  Rig r;
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(1.0);
  ASSERT_EQ(r.mti.machine_state(), S::Measuring);
  r.twin.unplug();
  r.run(0.5);
  EXPECT_GE(r.counter(C::Disconnects), 1u);
  EXPECT_NE(r.mti.machine_state(), S::Measuring);
  const std::uint64_t before = r.samples;
  r.twin.replug();
  r.run(1.5);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_GT(r.samples - before, 50u);
}

TEST(XsensMti, LegacyMtDataConfigurationAndStreaming) {
  Rig r(/*legacy=*/true);
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(1.0);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_TRUE(r.twin.legacy());
  EXPECT_EQ(r.twin.configured_rate_hz(), 100);  // SetPeriod 1152 x 1/115200 s
  EXPECT_GT(r.samples, 80u);
  EXPECT_NEAR(r.last.rate_of_turn_radps[2], 0.3, 1e-6);
  EXPECT_EQ(r.counter(C::DecodeErrors), 0u);
}
