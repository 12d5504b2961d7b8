#include "app/robotd/sd_notify.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "tests/support/run_process.hpp"

TEST(SdNotifier, IsANoOpWithoutSystemd) {
  unsetenv("NOTIFY_SOCKET");
  robot::app::SdNotifier n;
  EXPECT_FALSE(n.enabled());
  EXPECT_FALSE(n.notify("READY=1"));
}

TEST(SdNotifier, SendsDatagramsToNotifySocket) {
  const std::string path = robot::test::make_temp_dir("notify") + "/notify.sock";
  const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  setenv("NOTIFY_SOCKET", path.c_str(), 1);
  robot::app::SdNotifier n;
  ASSERT_TRUE(n.enabled());
  ASSERT_TRUE(n.notify("READY=1"));
  ASSERT_TRUE(n.notify("WATCHDOG=1"));
  char buf[64] = {};
  ASSERT_GT(recv(fd, buf, sizeof buf - 1, 0), 0);
  EXPECT_STREQ(buf, "READY=1");
  std::memset(buf, 0, sizeof buf);
  ASSERT_GT(recv(fd, buf, sizeof buf - 1, 0), 0);
  EXPECT_STREQ(buf, "WATCHDOG=1");
  EXPECT_EQ(n.sent(), 2u);
  unsetenv("NOTIFY_SOCKET");
  close(fd);
  unlink(path.c_str());
}
