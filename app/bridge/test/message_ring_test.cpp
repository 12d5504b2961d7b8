#include "app/bridge/message_ring.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>


namespace robot::bridge {
namespace {

std::vector<std::uint8_t> payload(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + i * 7);
  return v;
}

TEST(MessageRing, MessagesComeOutInOrderWithTheirChannelSequenceAndTime) {
  MessageRing ring(1024);
  for (std::uint32_t i = 0; i < 5; ++i) {
    const auto p = payload(10 + i, static_cast<std::uint8_t>(i));
    ASSERT_TRUE(ring.try_push(static_cast<std::uint16_t>(i + 3), i, 1000 + i, p.data(), p.size()));
  }
  for (std::uint32_t i = 0; i < 5; ++i) {
    RingMessage m;
    ASSERT_TRUE(ring.peek(m));
    EXPECT_EQ(m.channel, i + 3);
    EXPECT_EQ(m.sequence, i);
    EXPECT_EQ(m.log_time_ns, 1000 + i);
    EXPECT_EQ(std::vector<std::uint8_t>(m.data, m.data + m.size), payload(10 + i, static_cast<std::uint8_t>(i)));
    ring.pop();
  }
  RingMessage m;
  EXPECT_FALSE(ring.peek(m));
}

TEST(MessageRing, AFullRingRefusesAndCountsAndTakesMoreOnceRead) {
  MessageRing ring(1024);
  const auto p = payload(100, 1);  // 24 + 104 bytes each: 8 fit in 1024
  int pushed = 0;
  while (ring.try_push(0, 0, 0, p.data(), p.size())) ++pushed;
  EXPECT_EQ(pushed, 8);
  EXPECT_EQ(ring.refused(), 1u);
  RingMessage m;
  ASSERT_TRUE(ring.peek(m));
  ring.pop();
  EXPECT_TRUE(ring.try_push(0, 0, 0, p.data(), p.size()));
}

TEST(MessageRing, AMessageLargerThanAQuarterIsRefusedNotWedged) {
  MessageRing ring(1024);
  const auto big = payload(300, 2);
  EXPECT_FALSE(ring.try_push(0, 0, 0, big.data(), big.size()));
  EXPECT_EQ(ring.refused(), 1u);
  const auto small = payload(8, 3);
  EXPECT_TRUE(ring.try_push(0, 0, 0, small.data(), small.size()));
}

TEST(MessageRing, WrapsAroundTheEndOfTheBufferForEverySize) {
  // Sizes chosen so that messages straddle the end at every offset, including the tails too short
  // for a wrap marker (8 and 16 bytes).
  MessageRing ring(1000);
  std::uint32_t next_out = 0;
  for (std::uint32_t i = 0; i < 2000; ++i) {
    const auto p = payload(1 + (i * 37) % 200, static_cast<std::uint8_t>(i));
    ASSERT_TRUE(ring.try_push(1, i, i, p.data(), p.size())) << i;
    if (i >= 1) {  // keep a backlog of one message
      RingMessage m;
      ASSERT_TRUE(ring.peek(m));
      ASSERT_EQ(m.sequence, next_out);
      ASSERT_EQ(std::vector<std::uint8_t>(m.data, m.data + m.size), payload(1 + (next_out * 37) % 200, static_cast<std::uint8_t>(next_out)));
      ring.pop();
      ++next_out;
    }
  }
  RingMessage m;
  while (ring.peek(m)) {
    ASSERT_EQ(m.sequence, next_out++);
    ring.pop();
  }
  EXPECT_EQ(next_out, 2000u);
}

TEST(MessageRing, ProducerAndConsumerOnTwoThreadsLoseNothingTheyAccepted) {
  MessageRing ring(4096);
  constexpr std::uint32_t kCount = 200000;
  std::vector<std::uint32_t> accepted;
  accepted.reserve(kCount);
  std::thread producer([&] {
    for (std::uint32_t i = 0; i < kCount; ++i) {
      std::uint8_t buf[64];
      const std::size_t n = 4 + i % 60;
      for (std::size_t k = 0; k < n; ++k) buf[k] = static_cast<std::uint8_t>(i + k);
      if (ring.try_push(2, i, i, buf, n)) accepted.push_back(i);
    }
  });
  std::vector<std::uint32_t> got;
  got.reserve(kCount);
  for (;;) {
    RingMessage m;
    while (ring.peek(m)) {
      bool ok = m.size == 4 + m.sequence % 60;
      for (std::size_t k = 0; ok && k < m.size; ++k) ok = m.data[k] == static_cast<std::uint8_t>(m.sequence + k);
      ASSERT_TRUE(ok) << "message " << m.sequence << " corrupted";
      got.push_back(m.sequence);
      ring.pop();
    }
    if (got.size() + ring.refused() == kCount) break;
  }
  producer.join();
  RingMessage m;
  while (ring.peek(m)) {
    got.push_back(m.sequence);
    ring.pop();
  }
  EXPECT_EQ(got, accepted);
  EXPECT_EQ(got.size() + ring.refused(), kCount);
}

}  // namespace
}  // namespace robot::bridge
