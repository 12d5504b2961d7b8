#include "drivers/xsens/mtdata2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/xsens/legacy_configuration.hpp"
#include "drivers/xsens/mtdata_legacy.hpp"
#include "drivers/xsens/output_configuration.hpp"
#include "drivers/xsens/xbus.hpp"

using namespace robot::drivers::xsens;

namespace {
// An MTData2 frame typed in from the protocol description: XDI (BE16), size, big-endian values.
std::vector<std::uint8_t> handmade_frame() {
  const std::vector<std::uint8_t> payload = {
      0x10, 0x20, 0x02, 0x00, 0x2A,                                // PacketCounter = 42
      0x10, 0x60, 0x04, 0x00, 0x01, 0x86, 0xA0,                    // SampleTimeFine = 100000 (10 s)
      0x20, 0x10, 0x10, 0x3F, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,              // Quaternion float32 ENU (1, 0, 0, 0)
      0x80, 0x20, 0x0C, 0x3F, 0x00, 0x00, 0x00, 0xBF, 0x80, 0x00, 0x00,
      0x3E, 0x80, 0x00, 0x00,                                      // RateOfTurn (0.5, -1.0, 0.25) rad/s
      0x40, 0x20, 0x0C, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x41, 0x1C, 0xF5, 0xC3,                                      // Acceleration (0, 0, 9.81) m/s^2
      0x08, 0x10, 0x04, 0x41, 0xC8, 0x00, 0x00,                    // Temperature 25 C: not used, skipped
  };
  std::vector<std::uint8_t> frame = {0xFA, 0xFF, 0x36, static_cast<std::uint8_t>(payload.size())};
  frame.insert(frame.end(), payload.begin(), payload.end());
  std::uint8_t sum = 0;  // checksum by its definition: BID .. CHECKSUM sums to zero
  for (std::size_t i = 1; i < frame.size(); ++i) sum = static_cast<std::uint8_t>(sum + frame[i]);
  frame.push_back(static_cast<std::uint8_t>(0x100 - sum));
  return frame;
}
}  // namespace

TEST(MtData2, DecodesAHandTypedFrame) {
  XbusParser p;
  XbusMessage m;
  bool got = false;
  for (std::uint8_t b : handmade_frame()) got |= p.push(b, m);
  ASSERT_TRUE(got);
  ASSERT_EQ(m.mid, kMtData2);
  MtData2 d;
  ASSERT_TRUE(decode_mtdata2(m.data, m.length, d));
  EXPECT_EQ(d.packet_counter, 42);
  EXPECT_EQ(d.sample_time_fine, 100000u);
  EXPECT_DOUBLE_EQ(d.quaternion_wxyz[0], 1.0);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[0], 0.5);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[1], -1.0);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[2], 0.25);
  EXPECT_NEAR(d.acceleration_mps2[2], 9.81, 1e-6);
  EXPECT_EQ(d.unknown_items, 1u);
  EXPECT_EQ(d.coordinates, CoordinateSystem::Enu);
}

TEST(MtData2, FixedPointAndDoubleFormats) {
  const std::vector<std::uint8_t> payload = {
      0x80, 0x22, 0x12, 0x80, 0x00, 0x00, 0x00, 0x00, 0x01,   // fp1632: 1.5
      0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF,                     // fp1632: -1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                     // fp1632: 0
      0x40, 0x21, 0x0C, 0xFF, 0xD8, 0x00, 0x00,               // fp1220: -2.5
      0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,         // fp1220: 1.0, 0
  };
  MtData2 d;
  ASSERT_TRUE(decode_mtdata2(payload.data(), payload.size(), d));
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[0], 1.5);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[1], -1.0);
  EXPECT_DOUBLE_EQ(d.acceleration_mps2[0], -2.5);
  EXPECT_DOUBLE_EQ(d.acceleration_mps2[1], 1.0);
  const std::vector<std::uint8_t> dbl = {0x80, 0x23, 0x18, 0x3F, 0xF0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                         0xC0, 0x00, 0, 0, 0, 0, 0, 0};
  ASSERT_TRUE(decode_mtdata2(dbl.data(), dbl.size(), d));
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[0], 1.0);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[2], -2.0);
}

TEST(MtData2, NedOutputIsConvertedToRep103) {
  const std::vector<std::uint8_t> payload = {0x80, 0x24, 0x0C, 0, 0, 0, 0, 0, 0, 0, 0, 0x3F, 0x80, 0, 0,  // NED z = 1
                                             0x40, 0x24, 0x0C, 0, 0, 0, 0, 0, 0, 0, 0, 0xC1, 0x1C, 0xF5, 0xC3};  // NED: -g down
  MtData2 d;
  ASSERT_TRUE(decode_mtdata2(payload.data(), payload.size(), d));
  EXPECT_EQ(d.vector_coordinates, CoordinateSystem::Ned);
  to_rep103(d);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[2], -1.0);  // turning right about "down" is turning clockwise about up
  EXPECT_NEAR(d.acceleration_mps2[2], 9.81, 1e-6);
}

TEST(MtData2, MalformedPayloadsAreRejected) {
  MtData2 d;
  const std::vector<std::uint8_t> overrun = {0x10, 0x20, 0x05, 0x00};
  EXPECT_FALSE(decode_mtdata2(overrun.data(), overrun.size(), d));
  const std::vector<std::uint8_t> wrong_size = {0x80, 0x20, 0x08, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(decode_mtdata2(wrong_size.data(), wrong_size.size(), d));
  const std::vector<std::uint8_t> half_identifier = {0x10};  // shorter than an item header
  EXPECT_FALSE(decode_mtdata2(half_identifier.data(), half_identifier.size(), d));
}

TEST(MtDataLegacy, DecodesTheCalibratedPlusQuaternionLayout) {
  std::vector<std::uint8_t> p = {
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x41, 0x1C, 0xF5, 0xC3,  // acc (0, 0, 9.81)
      0x3F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xBE, 0x80, 0x00, 0x00,  // gyr (0.5, 0, -0.25)
      0x3E, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00,  // mag (unused)
      0x3F, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // q = 1
      0x12, 0x34,                                                              // sample counter
  };
  MtData2 d;
  ASSERT_TRUE(decode_mtdata_legacy(p.data(), p.size(), d));
  EXPECT_NEAR(d.acceleration_mps2[2], 9.81, 1e-6);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[0], 0.5);
  EXPECT_DOUBLE_EQ(d.rate_of_turn_radps[2], -0.25);
  EXPECT_DOUBLE_EQ(d.quaternion_wxyz[0], 1.0);
  EXPECT_EQ(d.packet_counter, 0x1234);
  EXPECT_EQ(d.coordinates, CoordinateSystem::Nwu);  // the 2008 MTi's default earth frame
  p.pop_back();
  EXPECT_FALSE(decode_mtdata_legacy(p.data(), p.size(), d));  // wrong length: refused
}

// SetPeriod takes 225..1152 ticks of 1/115200 s (512..100 Hz); slower rates need the output skip
// factor. The old driver sent 57600 ticks for 2 Hz, which the device refuses.
TEST(LegacyConfiguration, PeriodInRangeAndASkipFactorBelowOneHundredHertz) {
  const auto f = NumberFormat::Float32;
  const auto c = CoordinateSystem::Nwu;
  EXPECT_EQ(make_legacy_configuration(100, f, c).period, 1152);
  EXPECT_EQ(make_legacy_configuration(100, f, c).skip, 0);
  EXPECT_EQ(make_legacy_configuration(400, f, c).period, 288);
  EXPECT_EQ(make_legacy_configuration(512, f, c).period, 225);
  EXPECT_EQ(make_legacy_configuration(513, f, c).period, 0);
  const auto two = make_legacy_configuration(2, f, c);
  EXPECT_EQ(two.period, 1152);
  EXPECT_EQ(two.skip, 49);
  EXPECT_DOUBLE_EQ(legacy_output_rate_hz(two), 2.0);
  const auto one = make_legacy_configuration(1, f, c);
  EXPECT_EQ(one.period * (one.skip + 1), 115200);
  const auto thirty = make_legacy_configuration(30, f, c);  // 3840 ticks: 4 x 960
  EXPECT_EQ(thirty.period, 960);
  EXPECT_EQ(thirty.skip, 3);
  for (int r = 1; r <= 512; ++r) {
    const auto l = make_legacy_configuration(r, f, c);
    ASSERT_GE(l.period, 225) << r;
    ASSERT_LE(l.period, 1152) << r;
    EXPECT_NEAR(legacy_output_rate_hz(l), r, r * 0.5 / l.period + 1e-9) << r;  // the nearest whole tick
  }
  EXPECT_EQ(make_legacy_configuration(0, f, c).period, 0);
  EXPECT_EQ(make_legacy_configuration(100, NumberFormat::Float64, c).period, 0);  // no doubles on that generation
  EXPECT_EQ(make_legacy_configuration(100, f, CoordinateSystem::Enu).period, 0);  // it knows NWU and NED
}

TEST(LegacyConfiguration, SettingsAskForTheCounterQuaternionNoMagnetometerAndTheFrame) {
  const auto l = make_legacy_configuration(100, NumberFormat::Fp1220, CoordinateSystem::Ned);
  EXPECT_EQ(l.layout.mode, 0x0006);
  EXPECT_EQ(l.layout.settings, 0x80000141u);
  EXPECT_EQ(legacy_payload_bytes(l.layout), 6u * 4 + 4u * 4 + 2);
  EXPECT_EQ(legacy_payload_bytes(LegacyLayout{}), 54u);  // with the magnetometer, as before
}

TEST(OutputConfiguration, TheRequestCarriesFormatFrameAndRatesAndOnlyAnIdenticalAckMatches) {
  const OutputRequest r = make_output_request(100, 50, NumberFormat::Float64, CoordinateSystem::Ned);
  const std::vector<std::uint8_t> expected = {0x10, 0x20, 0xFF, 0xFF, 0x10, 0x60, 0xFF, 0xFF, 0x20, 0x17, 0x00, 0x32,
                                              0x80, 0x27, 0x00, 0x64, 0x40, 0x27, 0x00, 0x64};
  ASSERT_EQ(std::vector<std::uint8_t>(r.bytes, r.bytes + r.size()), expected);
  EXPECT_TRUE(output_ack_matches(r, expected.data(), expected.size()));
  auto lowered = expected;
  lowered[11] = 0x19;  // the quaternion at 25 Hz instead of 50
  EXPECT_FALSE(output_ack_matches(r, lowered.data(), lowered.size()));
  auto enu = expected;
  enu[13] = 0x23;  // rate of turn in ENU: the device did not take NED
  EXPECT_FALSE(output_ack_matches(r, enu.data(), enu.size()));
  EXPECT_FALSE(output_ack_matches(r, expected.data(), expected.size() - 4));  // an item dropped
  EXPECT_TRUE(mtdata2_rate_supported(400));
  EXPECT_TRUE(mtdata2_rate_supported(16));
  EXPECT_FALSE(mtdata2_rate_supported(30));
  EXPECT_FALSE(mtdata2_rate_supported(800));
}

TEST(MtData2, NwuOrientationIsTurnedIntoEnu) {
  MtData2 d;
  d.has_quaternion = true;
  d.coordinates = CoordinateSystem::Nwu;  // identity in NWU: facing north
  to_rep103(d);
  // Facing north in ENU is a yaw of +90 degrees: (cos 45, 0, 0, sin 45).
  EXPECT_NEAR(d.quaternion_wxyz[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(d.quaternion_wxyz[3], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(d.coordinates, CoordinateSystem::Enu);
}
