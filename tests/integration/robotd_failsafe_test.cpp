// The drives stop the wheels by themselves when robotd dies. The drive twins run in a process of
// their own (`robot hil-twins`), as real drives would; robotd talks to them over a UNIX socket
// carrying struct can_frame. robotd is killed with SIGKILL while the base drives at >= 0.5 m/s:
// nothing of robotd runs after that, so only the drives' own supervision (heartbeat consumer,
// RPDO deadline, quick stop on communication loss, all written by robotd at start-up) can stop
// the motors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/twin_log.hpp"

using namespace robot::test;


TEST(RobotdFailSafe, DrivesStopByThemselvesWhenRobotdIsKilled) {
  const std::string dir = robot::test::make_temp_dir("failsafe");
  const std::string sock = dir + "/can.sock", log = dir + "/twins.csv";
  const std::string cfg = robot_file_with_external_drives(sock);
  ASSERT_FALSE(cfg.empty());
  robot::test::write_file(dir + "/robot.yaml", cfg);

  const int twins = robot::test::spawn({ROBOT_BIN, "hil-twins", "--socket", sock, "--log", log, "--seconds", "60"}, dir + "/twins.err");
  ASSERT_GT(twins, 0);
  ASSERT_TRUE(wait_for_file(sock, 2)) << robot::test::read_file(dir + "/twins.err");
  const int robotd = robot::test::spawn({ROBOTD_BIN, "--config", dir + "/robot.yaml", "--duration", "30", "--quiet"}, dir + "/robotd.err");
  ASSERT_GT(robotd, 0);

  // Wait for both motors at >= 0.5 m/s.
  bool cruising = false;
  for (int i = 0; i < 1500 && !cruising; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::vector<TwinRow> rows = read_twin_log(log);
    double v[3] = {0, 0, 0};
    for (auto it = rows.rbegin(); it != rows.rend() && it - rows.rbegin() < 2; ++it)
      if (it->node >= 1 && it->node <= 2) v[it->node] = std::fabs(it->velocity);
    cruising = v[1] >= kHalfMetrePerSecondCounts && v[2] >= kHalfMetrePerSecondCounts;
  }
  if (!cruising) {
    ::kill(robotd, SIGKILL);
    ::kill(twins, SIGTERM);
    FAIL() << "the base never reached 0.5 m/s\n" << robot::test::read_file(dir + "/robotd.err");
  }
  const long long killed_ns = monotonic_ns();
  ASSERT_EQ(::kill(robotd, SIGKILL), 0);
  EXPECT_EQ(robot::test::wait_exit(robotd, 5), 128 + SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ::kill(twins, SIGTERM);
  EXPECT_EQ(robot::test::wait_exit(twins, 5), 0) << robot::test::read_file(dir + "/twins.err");

  // The first log time after the kill at which both motors stand still, and stay still.
  const std::vector<TwinRow> rows = read_twin_log(log);
  long long still_since[3] = {-1, -1, -1};
  int losses[3] = {0, 0, 0};
  for (const TwinRow& r : rows) {
    if (r.node < 1 || r.node > 2 || r.t_ns < killed_ns) continue;
    if (r.velocity == 0) {
      if (still_since[r.node] < 0) still_since[r.node] = r.t_ns;
    } else {
      still_since[r.node] = -1;
    }
    losses[r.node] = r.losses;
  }
  ASSERT_GE(still_since[1], 0) << "motor 1 still turning 1 s after robotd died";
  ASSERT_GE(still_since[2], 0) << "motor 2 still turning 1 s after robotd died";
  const double stop_s = static_cast<double>(std::max(still_since[1], still_since[2]) - killed_ns) * 1e-9;
  std::printf("[ failsafe ] standstill %.3f s after SIGKILL (RPDO deadline 0.08 s + quick stop from 0.6 m/s at 50 rad/s^2)\n", stop_s);
  EXPECT_LE(stop_s, 0.25);
  EXPECT_GE(losses[1], 1);  // the drives noticed their master's silence themselves
  EXPECT_GE(losses[2], 1);
}
