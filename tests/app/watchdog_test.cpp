// The housekeeping loop feeds the systemd watchdog only while every watched loop advances.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "app/robotd/housekeeping_loop.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {
struct Nop : runtime::LoopBody {
  void step(hal::timestamp_ns) noexcept override {}
};

int count_datagrams(int fd, const char* text) {
  int n = 0;
  char buf[64];
  while (true) {
    std::memset(buf, 0, sizeof buf);
    const ssize_t r = recv(fd, buf, sizeof buf - 1, MSG_DONTWAIT);
    if (r <= 0) return n;
    n += std::strcmp(buf, text) == 0;
  }
}
}  // namespace

TEST(Watchdog, FedOnlyWhileEveryLoopAdvances) {
  const std::string path = test::make_temp_dir("wd") + "/notify.sock";
  const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  setenv("NOTIFY_SOCKET", path.c_str(), 1);

  app::SdNotifier notifier;
  hal::Mailbox<app::ControlSnapshot> snaps;
  app::TrajectoryLog log(100);
  app::HousekeepingOptions opt;
  opt.print_status = false;
  opt.watchdog_check_s = 0.5;
  app::HousekeepingLoop hk(opt, snaps, nullptr, log, notifier);
  Nop a, b;
  runtime::LoopConfig cfg;
  runtime::LoopRunner ra(a, cfg), rb(b, cfg);
  hk.watch(ra);
  hk.watch(rb);

  hal::timestamp_ns t = 0;
  auto tick = [&](bool b_alive) {  // 100 ms of robot time
    for (int i = 0; i < 10; ++i) {
      ra.run_cycle(t, 0, 0);
      if (b_alive) rb.run_cycle(t, 0, 0);
      t += 10 * hal::kNsPerMs;
    }
    hk.step(t);
  };
  for (int i = 0; i < 20; ++i) tick(true);  // 2 s healthy: fed every 0.5 s
  EXPECT_GE(count_datagrams(fd, "WATCHDOG=1"), 3);
  EXPECT_EQ(hk.watchdog_stalls(), 0u);
  // Loop b sticks. The first check after that may still see progress made before it stuck;
  // from the next check on the watchdog must starve.
  for (int i = 0; i < 6; ++i) tick(false);
  count_datagrams(fd, "WATCHDOG=1");
  for (int i = 0; i < 20; ++i) tick(false);
  EXPECT_EQ(count_datagrams(fd, "WATCHDOG=1"), 0);
  EXPECT_GE(hk.watchdog_stalls(), 3u);
  for (int i = 0; i < 10; ++i) tick(true);  // recovered
  EXPECT_GE(count_datagrams(fd, "WATCHDOG=1"), 1);

  unsetenv("NOTIFY_SOCKET");
  close(fd);
  unlink(path.c_str());
}
