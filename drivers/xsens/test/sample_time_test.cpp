// SampleTimeFine to the robot clock: wraps are steps forward, a device clock that restarts is a
// new lock (counted by the caller), and no stamp is after its arrival or older than max_age.
#include "drivers/xsens/sample_time.hpp"

#include <gtest/gtest.h>

using namespace robot;
using drivers::xsens::SampleTimeConverter;

namespace {
constexpr hal::duration_ns kTick = 100'000;  // 10 kHz
constexpr hal::duration_ns kMaxAge = 200 * hal::kNsPerMs;
constexpr hal::timestamp_ns kT0 = 5'000 * hal::kNsPerS;
}  // namespace

TEST(SampleTimeConverter, FollowsTheDeviceClockAcrossA32BitWrap) {
  SampleTimeConverter c(200.0, kMaxAge);
  std::uint32_t stf = 0xFFFFFFFFu - 500;  // 4.97 days of uptime, 50 ms before the wrap
  bool relocked = true;
  for (int i = 0; i < 20; ++i) {
    const hal::timestamp_ns rx = kT0 + i * 10 * hal::kNsPerMs + 300'000;  // 0.3 ms transport
    const hal::timestamp_ns t = c.convert(stf, rx, relocked);
    EXPECT_FALSE(relocked) << i;
    EXPECT_EQ(rx - t, 0) << i;  // a constant delay is absorbed into the offset
    stf += 100;                       // 10 ms
  }
  EXPECT_EQ(c.wraps(), 1u);
}

TEST(SampleTimeConverter, ADeviceClockThatWentBackIsANewLock) {
  SampleTimeConverter c(200.0, kMaxAge);
  const std::uint32_t hour = 3600 * 10'000;
  c.convert(hour, kT0);
  bool relocked = false;
  c.convert(hour + 100, kT0 + 10 * hal::kNsPerMs, relocked);
  EXPECT_FALSE(relocked);
  // Rebooted: 0.7 s later the device reports 0.1 s of uptime. Without the relock this sample
  // would be dated an hour before it arrived.
  const hal::timestamp_ns rx = kT0 + 710 * hal::kNsPerMs;
  EXPECT_EQ(c.convert(1000, rx, relocked), rx);
  EXPECT_TRUE(relocked);
  EXPECT_EQ(c.convert(1100, rx + 10 * hal::kNsPerMs, relocked), rx + 10 * hal::kNsPerMs);
  EXPECT_FALSE(relocked);
}

TEST(SampleTimeConverter, ARebootAfterMoreThanHalfTheCounterLooksForwardAndIsStillANewLock) {
  SampleTimeConverter c(200.0, kMaxAge);
  const std::uint32_t three_days = 3u * 86400u * 10'000u;  // > 2^31 ticks
  c.convert(three_days, kT0);
  bool relocked = false;
  const hal::timestamp_ns rx = kT0 + 700 * hal::kNsPerMs;
  EXPECT_EQ(c.convert(1000, rx, relocked), rx);  // modulo 2^32 this is 1.97 days forward in 0.7 s
  EXPECT_TRUE(relocked);
}

TEST(SampleTimeConverter, NoStampAfterItsArrivalNorOlderThanMaxAge) {
  SampleTimeConverter c(200.0, kMaxAge);
  bool relocked = false;
  // Device tick 10'000 is robot time kT0. First lock on a sample that was queued 30 ms...
  EXPECT_EQ(c.convert(10'000, kT0 + 30 * hal::kNsPerMs), kT0 + 30 * hal::kNsPerMs);
  // ... then a prompt one (0.5 ms) pulls the offset down to its delay.
  const hal::duration_ns d = 500'000;
  EXPECT_EQ(c.convert(10'300, kT0 + 30 * hal::kNsPerMs + d, relocked), kT0 + 30 * hal::kNsPerMs + d);
  // A backlog read 100 ms late is stamped when it was taken, not when read (give or take the
  // offset's creep, 200 ppm of the 110 ms since the last sample)...
  EXPECT_NEAR(static_cast<double>(c.convert(10'400, kT0 + 140 * hal::kNsPerMs, relocked)),
              static_cast<double>(kT0 + 40 * hal::kNsPerMs + d), 25'000);
  EXPECT_FALSE(relocked);
  // ... but a device clock slower than the drift allowance (half speed here) is not followed
  // into the past for ever: once a stamp would be more than max_age old, the lock starts over.
  hal::timestamp_ns rx = kT0 + 140 * hal::kNsPerMs;
  std::uint32_t stf = 10'400;
  int relocks = 0;
  for (int i = 0; i < 100; ++i) {
    rx += 20 * hal::kNsPerMs;
    stf += 100;
    const hal::timestamp_ns t = c.convert(stf, rx, relocked);
    relocks += relocked;
    EXPECT_LE(t, rx);
    EXPECT_LE(rx - t, kMaxAge);
  }
  EXPECT_GE(relocks, 1);
}

TEST(SampleTimeConverter, ResetReportsWhetherALockWasLost) {
  SampleTimeConverter c;
  EXPECT_FALSE(c.reset());
  c.convert(1, kT0);
  EXPECT_TRUE(c.locked());
  EXPECT_TRUE(c.reset());
  EXPECT_FALSE(c.locked());
  EXPECT_FALSE(c.reset());
}
