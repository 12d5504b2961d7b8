// The MTi driver against its byte-level twin on a pty: start-up, streaming, garbage, checksum
// errors, a pause, and an unplug/replug, all without restarting the driver; the legacy protocol's
// SetPeriod range. Power cycles are in xsens_mti_power_cycle_test.cpp.
#include "drivers/xsens/xsens_mti.hpp"

#include <gtest/gtest.h>

#include "drivers/xsens/mtdata_legacy.hpp"
#include "drivers/xsens/test/mti_rig.hpp"

using namespace robot;

namespace {
struct Rig : test::MtiRig {
  explicit Rig(bool legacy = false) : test::MtiRig(test::RigOptions{.legacy = legacy}) {}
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

// SetPeriod is 16 bits of 1/115200 s: 1 Hz (115200) does not fit and used to be sent truncated
// (49664, 2.32 Hz). The legacy driver refuses it; MTData2 takes its rate in Hz and is not limited.
TEST(XsensMti, LegacyRefusesARateWhosePeriodDoesNotFitSixteenBits) {
  using drivers::xsens::kLegacyMinRateHz;
  EXPECT_EQ(Rig(true).mti.configure(), hal::Status::Ok);
  {
    test::MtiRig r(test::RigOptions{.legacy = true, .rate_hz = kLegacyMinRateHz - 1});
    EXPECT_EQ(r.mti.configure(), hal::Status::InvalidArgument);
    EXPECT_EQ(r.mti.activate(), hal::Status::NotConfigured);
  }
  {
    test::MtiRig r(test::RigOptions{.legacy = false, .rate_hz = kLegacyMinRateHz - 1});
    EXPECT_EQ(r.mti.configure(), hal::Status::Ok);
  }
  // The slowest legacy rate goes over the wire intact: the twin decodes 57600 and streams at 2 Hz.
  test::MtiRig r(test::RigOptions{.legacy = true, .rate_hz = kLegacyMinRateHz, .data_timeout_s = 1.0});
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(3.0);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_EQ(r.twin.configured_rate_hz(), 2);
  EXPECT_GE(r.samples, 4u);
  EXPECT_LE(r.samples, 7u);
}
