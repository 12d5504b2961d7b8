#include "app/bridge/live_bus.hpp"

#include <gtest/gtest.h>

namespace robot::bridge {
namespace {

TEST(LiveBus, ChannelsCarryTheirSchemaAndOnlyWantedChannelsReachAConsumer) {
  LiveBus bus;
  LiveConsumer& a = bus.add_consumer("a", 1 << 16);
  LiveConsumer& b = bus.add_consumer("b", 1 << 16);
  const std::uint16_t s = bus.add_schema("nav_msgs/msg/Odometry", "ros2msg", "text");
  const std::uint16_t odom = bus.add_channel(s, "/odom", "cdr");
  const std::uint16_t img = bus.add_channel(s, "/camera", "cdr");
  const auto chans = bus.channels();
  ASSERT_EQ(chans.size(), 2u);
  EXPECT_EQ(chans[odom].topic, "/odom");
  EXPECT_EQ(chans[odom].schema_name, "nav_msgs/msg/Odometry");
  EXPECT_EQ(chans[odom].schema_encoding, "ros2msg");
  EXPECT_EQ(bus.channels_version(), 2u);

  a.want(odom, true);
  b.want(img, true);
  const std::uint8_t data[4] = {1, 2, 3, 4};
  bus.write(odom, 1, 10, 10, data, 4);
  bus.write(img, 2, 20, 20, data, 4);
  RingMessage m;
  ASSERT_TRUE(a.ring().peek(m));
  EXPECT_EQ(m.channel, odom);
  a.ring().pop();
  EXPECT_FALSE(a.ring().peek(m));
  ASSERT_TRUE(b.ring().peek(m));
  EXPECT_EQ(m.channel, img);
  EXPECT_EQ(bus.offered(), 2u);
}

TEST(LiveBus, AConsumerThatStopsReadingLosesMessagesCountedAndDoesNotHoldUpTheOther) {
  LiveBus bus;
  LiveConsumer& stuck = bus.add_consumer("stuck", 4096);
  LiveConsumer& live = bus.add_consumer("live", 1 << 20);
  const std::uint16_t ch = bus.add_channel(bus.add_schema("s", "ros2msg", ""), "/x", "cdr");
  stuck.want(ch, true);
  live.want(ch, true);
  std::uint8_t data[200] = {};
  int live_got = 0;
  for (int i = 0; i < 1000; ++i) {
    bus.write(ch, static_cast<std::uint32_t>(i), 0, 0, data, sizeof data);
    RingMessage m;
    while (live.ring().peek(m)) {
      ++live_got;
      live.ring().pop();
    }
  }
  EXPECT_EQ(live_got, 1000);
  EXPECT_EQ(live.ring().refused(), 0u);
  EXPECT_GT(stuck.ring().refused(), 900u);
  EXPECT_EQ(bus.dropped(), stuck.ring().refused());
}

TEST(LiveBus, AChannelOutsideTheWantedTableIsNeverWanted) {
  LiveConsumer c("c", 4096);
  c.want(LiveConsumer::kMaxChannels + 5, true);
  EXPECT_FALSE(c.wants(LiveConsumer::kMaxChannels + 5));
}

}  // namespace
}  // namespace robot::bridge
