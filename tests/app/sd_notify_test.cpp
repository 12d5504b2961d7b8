#include "app/robotd/sd_notify.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/support/notify_socket.hpp"

TEST(SdNotifier, IsANoOpWithoutSystemd) {
  unsetenv("NOTIFY_SOCKET");
  robot::app::SdNotifier n;
  EXPECT_FALSE(n.enabled());
  EXPECT_FALSE(n.notify("READY=1"));
}

TEST(SdNotifier, SendsDatagramsToNotifySocket) {
  robot::test::NotifySocket sock;
  ASSERT_TRUE(sock.bound());
  robot::app::SdNotifier n;
  ASSERT_TRUE(n.enabled());
  ASSERT_TRUE(n.notify("READY=1"));
  ASSERT_TRUE(n.notify("WATCHDOG=1"));
  EXPECT_EQ(sock.receive(), "READY=1");
  EXPECT_EQ(sock.receive(), "WATCHDOG=1");
  EXPECT_EQ(n.sent(), 2u);
}
