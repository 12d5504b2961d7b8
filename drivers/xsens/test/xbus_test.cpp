#include "drivers/xsens/xbus.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace robot::drivers::xsens;

namespace {
std::vector<XbusMessage> feed(XbusParser& p, const std::vector<std::uint8_t>& bytes, std::vector<std::vector<std::uint8_t>>* payloads = nullptr) {
  std::vector<XbusMessage> out;
  XbusMessage m;
  for (std::uint8_t b : bytes)
    if (p.push(b, m)) {
      out.push_back(m);
      if (payloads) payloads->emplace_back(m.data, m.data + m.length);
    }
  return out;
}
}  // namespace

TEST(Xbus, DecodesFramesWrittenFromTheProtocolDescription) {
  // GoToConfig, GoToMeasurement and WakeUpAck as the MT manual spells them: FA FF MID 00 CS.
  XbusParser p;
  const auto msgs = feed(p, {0xFA, 0xFF, 0x30, 0x00, 0xD1, 0xFA, 0xFF, 0x10, 0x00, 0xF1, 0xFA, 0xFF, 0x3F, 0x00, 0xC2});
  ASSERT_EQ(msgs.size(), 3u);
  EXPECT_EQ(msgs[0].mid, kGoToConfig);
  EXPECT_EQ(msgs[1].mid, kGoToMeasurement);
  EXPECT_EQ(msgs[2].mid, kWakeUpAck);
  EXPECT_EQ(p.counters().bad_checksums, 0u);
}

TEST(Xbus, EncoderMatchesTheManualAndHandlesExtendedLength) {
  std::uint8_t buf[4096];
  ASSERT_EQ(xbus_encode(kGoToConfig, nullptr, 0, buf, sizeof buf), 5u);
  EXPECT_EQ(buf[4], 0xD1);
  std::vector<std::uint8_t> big(300);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i * 7);
  const std::size_t n = xbus_encode(kMtData2, big.data(), static_cast<std::uint16_t>(big.size()), buf, sizeof buf);
  ASSERT_EQ(n, 6u + 300u + 1u);
  EXPECT_EQ(buf[3], 0xFF);  // extended length marker
  EXPECT_EQ((buf[4] << 8) | buf[5], 300);
  XbusParser p;
  std::vector<std::vector<std::uint8_t>> payloads;
  feed(p, std::vector<std::uint8_t>(buf, buf + n), &payloads);
  ASSERT_EQ(payloads.size(), 1u);
  EXPECT_EQ(payloads[0], big);
  EXPECT_EQ(xbus_encode(kMtData2, big.data(), 300, buf, 10), 0u);  // does not fit: refused
}

TEST(Xbus, ResynchronisesAfterGarbageWithoutLosingAFollowingFrame) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 1000; ++i) stream.push_back(static_cast<std::uint8_t>(rng()));
  for (int i = 0; i < 50; ++i) stream.push_back(0xFA);  // many false preambles
  std::uint8_t frame[64];
  std::vector<std::uint8_t> valid;
  for (std::uint8_t k = 0; k < 10; ++k) {
    const std::uint8_t payload[3] = {k, static_cast<std::uint8_t>(k * 3), 0xFA};
    const std::size_t n = xbus_encode(kMtData2, payload, 3, frame, sizeof frame);
    valid.insert(valid.end(), frame, frame + n);
  }
  stream.insert(stream.end(), valid.begin(), valid.end());
  XbusParser p;
  std::vector<std::vector<std::uint8_t>> payloads;
  const auto msgs = feed(p, stream, &payloads);
  // Garbage may by chance contain a frame; the ten real ones must all be there, last, in order.
  ASSERT_GE(msgs.size(), 10u);
  for (std::uint8_t k = 0; k < 10; ++k) EXPECT_EQ(payloads[payloads.size() - 10 + k][0], k);
  EXPECT_GT(p.counters().bytes_skipped, 900u);
}

TEST(Xbus, BadChecksumIsCountedAndTheNextFrameStillArrives) {
  std::vector<std::uint8_t> s = {0xFA, 0xFF, 0x36, 0x02, 0x01, 0x02, 0x00};  // wrong checksum
  const std::vector<std::uint8_t> good = {0xFA, 0xFF, 0x10, 0x00, 0xF1};
  s.insert(s.end(), good.begin(), good.end());
  XbusParser p;
  const auto msgs = feed(p, s);
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(msgs[0].mid, kGoToMeasurement);
  EXPECT_EQ(p.counters().bad_checksums, 1u);
}

TEST(Xbus, AFrameWhoseFalsePreambleHidesTheRealOneIsFound) {
  // 0xFA 0xFA ...: the first preamble leads nowhere; the real frame starts at the second byte.
  XbusParser p;
  const auto msgs = feed(p, {0xFA, 0xFA, 0xFF, 0x30, 0x00, 0xD1});
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(msgs[0].mid, kGoToConfig);
}
