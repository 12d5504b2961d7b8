// The housekeeping loop feeds the systemd watchdog only while every watched loop advances.
#include <gtest/gtest.h>

#include "app/robotd/housekeeping_loop.hpp"
#include "tests/support/notify_socket.hpp"

using namespace robot;

namespace {
struct Nop : runtime::LoopBody {
  void step(hal::timestamp_ns) noexcept override {}
};

}  // namespace

TEST(Watchdog, FedOnlyWhileEveryLoopAdvances) {
  test::NotifySocket sock;
  ASSERT_TRUE(sock.bound());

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
  EXPECT_GE(sock.count("WATCHDOG=1"), 3);
  EXPECT_EQ(hk.watchdog_stalls(), 0u);
  // Loop b sticks. The first check after that may still see progress made before it stuck;
  // from the next check on the watchdog must starve.
  for (int i = 0; i < 6; ++i) tick(false);
  sock.count("WATCHDOG=1");
  for (int i = 0; i < 20; ++i) tick(false);
  EXPECT_EQ(sock.count("WATCHDOG=1"), 0);
  EXPECT_GE(hk.watchdog_stalls(), 3u);
  for (int i = 0; i < 10; ++i) tick(true);  // recovered
  EXPECT_GE(sock.count("WATCHDOG=1"), 1);
}
