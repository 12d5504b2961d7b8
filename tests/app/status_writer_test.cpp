// A journal that stops reading must not stall the loop that posts status lines (it feeds the
// watchdog): the writer's own thread blocks, posting stays instant, extra lines are dropped.
#include "app/robotd/status_writer.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

TEST(StatusWriter, AJournalThatStopsReadingNeverBlocksThePoster) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  ASSERT_GE(fcntl(fds[1], F_SETPIPE_SZ, 4096), 0);  // a small pipe that fills quickly
  const std::string line(200, 'x');
  {
    robot::app::StatusWriter w(fds[1]);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 500; ++i) w.post(line.data(), line.size());  // nobody reads fds[0]
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 0.5);  // 500 posts against a blocked journal; a blocking write would hang here
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_GT(w.dropped(), 0u);
    // Let the writer thread finish: drain the pipe so its blocked write returns.
    char buf[65536];
    fcntl(fds[0], F_SETFL, O_NONBLOCK);
    for (int i = 0; i < 200; ++i) {
      while (read(fds[0], buf, sizeof buf) > 0) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_GT(w.written(), 0u);
  }
  close(fds[0]);
  close(fds[1]);
}
