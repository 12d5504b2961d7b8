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

// The 2008 MTi samples at 100..512 Hz (SetPeriod 225..1152 ticks of 1/115200 s) and sends every
// (skip+1)-th sample: the old driver's SetPeriod of 57600 for 2 Hz is refused by the twin as by
// the device (error 0x03). MTData2 rates must divide 400 Hz, or the device would lower them.
TEST(XsensMti, SlowLegacyRatesUseTheSkipFactorAndMtData2RatesDivideFourHundred) {
  {
    test::MtiRig r(test::RigOptions{.legacy = false, .rate_hz = 30});
    EXPECT_EQ(r.mti.configure(), hal::Status::InvalidArgument);
    EXPECT_EQ(r.mti.activate(), hal::Status::NotConfigured);
  }
  {
    test::MtiRig r(test::RigOptions{.legacy = false, .rate_hz = 100, .orientation_rate_hz = 200});
    EXPECT_EQ(r.mti.configure(), hal::Status::InvalidArgument);  // orientation faster than the packets
  }
  test::MtiRig r(test::RigOptions{.legacy = true, .rate_hz = 2, .data_timeout_s = 1.0});
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(3.5);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_EQ(r.twin.legacy_output().period, 1152);
  EXPECT_EQ(r.twin.legacy_output().skip, 49);
  EXPECT_EQ(r.twin.configured_rate_hz(), 2);
  EXPECT_EQ(r.twin.errors_sent(), 0u);
  EXPECT_GE(r.samples, 5u);
  EXPECT_LE(r.samples, 7u);
}
