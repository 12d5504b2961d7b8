// robotd against drive twins in their own process (`robot hil-twins`) that behave as real drives
// do where our first master did not expect it: a drive with another identity at the node ID
// (robotd refuses it, exit 1, naming node and both identities), and a drive that reboots in the
// middle of the mission (factory objects, pre-operational): robotd sets it up again, waits for the
// operator's reset, and completes the mission.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/mini_json.hpp"
#include "tests/support/twin_log.hpp"

using namespace robot::test;

TEST(RobotdDriveProtocol, ADriveWithAnotherIdentityIsRefusedWithExit1) {
  const std::string dir = make_temp_dir("identity");
  const std::string sock = dir + "/can.sock", log = dir + "/twins.csv";
  const std::string cfg = robot_file_with_external_drives(sock);
  ASSERT_FALSE(cfg.empty());
  write_file(dir + "/robot.yaml", cfg);
  const int twins = spawn({ROBOT_BIN, "hil-twins", "--socket", sock, "--log", log, "--seconds", "60", "--vendor-id", "0x000000AB",
                           "--product-code", "0x1234"},
                          dir + "/twins.err");
  ASSERT_TRUE(wait_for_file(sock, 2)) << read_file(dir + "/twins.err");
  const long long t0 = monotonic_ns();
  const int robotd = spawn({ROBOTD_BIN, "--config", dir + "/robot.yaml", "--duration", "30", "--quiet"}, dir + "/robotd.err");
  const int code = wait_exit(robotd, 20);
  const double took_s = static_cast<double>(monotonic_ns() - t0) * 1e-9;
  ::kill(twins, SIGTERM);
  wait_exit(twins, 5);
  const std::string err = read_file(dir + "/robotd.err");
  EXPECT_EQ(code, 1) << err;
  EXPECT_LT(took_s, 10.0) << "robotd should stop at the refusal, not run its 30 s";
  EXPECT_NE(err.find("robotd: runtime fault: CAN node 1 (left drive) is not the drive the robot file names: its identity (0x1018) is "
                     "vendor_id 0x000000ab product_code 0x00001234, the robot file expects vendor_id 0x52425444 product_code "
                     "0x00000402 (canopen.vendor_id, canopen.product_code)"),
            std::string::npos)
      << err;
  // Nothing was started or moved.
  for (const TwinRow& r : read_twin_log(log)) {
    ASSERT_NE(r.nmt, 0x05) << "node " << r.node << " was started";
    ASSERT_EQ(r.velocity, 0.0);
  }
  std::fprintf(stderr, "identity refusal: exit %d after %.2f s\n", code, took_s);
}

TEST(RobotdDriveProtocol, ADriveRebootedMidMissionIsSetUpAgainAndTheMissionCompletes) {
  const std::string dir = make_temp_dir("reboot");
  const std::string sock = dir + "/can.sock", log = dir + "/twins.csv", ctl = dir + "/control.sock";
  const std::string cfg = robot_file_with_external_drives(sock);
  ASSERT_FALSE(cfg.empty());
  write_file(dir + "/robot.yaml", cfg);
  const int twins = spawn({ROBOT_BIN, "hil-twins", "--socket", sock, "--log", log, "--seconds", "90", "--reboot-at", "5",
                           "--reboot-node", "2"},
                          dir + "/twins.err");
  ASSERT_TRUE(wait_for_file(sock, 2)) << read_file(dir + "/twins.err");
  const int robotd = spawn({ROBOTD_BIN, "--config", dir + "/robot.yaml", "--duration", "45", "--quiet", "--report", dir,
                            "--control-socket", ctl},
                           dir + "/robotd.err");
  ASSERT_GT(robotd, 0);
  // The reboot: node 2 leaves operational; then robotd's set-up brings it back to operational.
  long long rebooted_ns = -1, back_ns = -1;
  bool was_operational = false;
  for (int i = 0; i < 3000 && back_ns < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    rebooted_ns = -1;
    was_operational = false;
    for (const TwinRow& r : read_twin_log(log)) {
      if (r.node != 2) continue;
      if (r.nmt == 0x05 && rebooted_ns < 0) was_operational = true;
      if (was_operational && r.nmt != 0x05 && rebooted_ns < 0) rebooted_ns = r.t_ns;
      if (rebooted_ns >= 0 && r.nmt == 0x05) {
        back_ns = r.t_ns;
        break;
      }
    }
  }
  ASSERT_GE(back_ns, 0) << "node 2 never came back to operational\n" << read_file(dir + "/robotd.err") << read_file(dir + "/twins.err");
  // The operator resets (robotd latched the reboot); retried while the set-up still runs.
  ProcessResult reset;
  for (int i = 0; i < 20; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    reset = run_args({ROBOT_BIN, "reset", "--socket", ctl});
    if (reset.exit_code == 0) break;
  }
  EXPECT_EQ(reset.exit_code, 0) << reset.out << reset.err;
  EXPECT_EQ(wait_exit(robotd, 60), 0) << read_file(dir + "/robotd.err");
  ::kill(twins, SIGTERM);
  wait_exit(twins, 5);
  const Json j = JsonParser::parse(read_file(dir + "/report.json"));
  EXPECT_EQ(j.at("base.node_reboots").num, 1.0);
  EXPECT_EQ(j.at("base.wrong_device").num, 0.0);
  EXPECT_GE(j.at("safety.resets_accepted").num, 1.0);
  EXPECT_TRUE(j.at("mission.complete").b) << "the mission did not complete after the reboot";
  EXPECT_LT(j.at("final_goal_error_odom_m").num, 0.15);  // no ground truth with drives in another process
  std::fprintf(stderr, "reboot: node 2 back in operational %.2f s after its reboot; mission complete %d, goal error (odometry) %.3f m\n",
               static_cast<double>(back_ns - rebooted_ns) * 1e-9, j.at("mission.complete").b, j.at("final_goal_error_odom_m").num);
}
