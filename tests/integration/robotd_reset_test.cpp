// A drive fault on a running robot and the operator's reset: the drives (in their own process,
// `robot hil-twins`) report an over-current by EMCY; robotd quick-stops both drives, drops the
// motor-enable output, refuses a reset while the cause persists, and continues the mission only
// after an explicit reset: `robot reset` over the control socket, or the reset button line.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/mini_json.hpp"
#include "tests/support/twin_log.hpp"

using namespace robot::test;

namespace {
struct FaultRun {
  std::string dir, log, sock, ctl;
  int twins = -1, robotd = -1;
  long long fault_ns = -1;

  // Twins fault node 1 at 5 s (after robotd connected) and hold the cause for 2 s. `edit` may
  // change the robot file.
  void start(const std::string& tag, const std::function<std::string(std::string)>& edit = nullptr) {
    dir = make_temp_dir(tag);
    log = dir + "/twins.csv";
    sock = dir + "/can.sock";
    ctl = dir + "/control.sock";
    std::string cfg = robot_file_with_external_drives(sock);
    if (edit) cfg = edit(cfg);
    ASSERT_FALSE(cfg.empty());
    write_file(dir + "/robot.yaml", cfg);
    twins = spawn({ROBOT_BIN, "hil-twins", "--socket", sock, "--log", log, "--seconds", "90", "--fault-at", "5", "--fault-node",
                   "1", "--fault-hold", "2"},
                  dir + "/twins.err");
    ASSERT_TRUE(wait_for_file(sock, 2)) << read_file(dir + "/twins.err");
    robotd = spawn({ROBOTD_BIN, "--config", dir + "/robot.yaml", "--duration", "45", "--quiet", "--report", dir, "--control-socket", ctl},
                   dir + "/robotd.err");
    ASSERT_GT(robotd, 0);
    for (int i = 0; i < 2000 && fault_ns < 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      for (const TwinRow& r : read_twin_log(log))
        if (r.node == 1 && r.fault()) {
          fault_ns = r.t_ns;
          break;
        }
    }
    ASSERT_GE(fault_ns, 0) << "the twin never faulted\n" << read_file(dir + "/robotd.err");
  }
  void sleep_until(double seconds_after_fault) const {
    const long long t = fault_ns + static_cast<long long>(seconds_after_fault * 1e9);
    while (monotonic_ns() < t) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ProcessResult reset() const { return run_args({ROBOT_BIN, "reset", "--socket", ctl}); }
  // Both motors' largest speed within [from, to] seconds after the fault.
  double max_speed(double from, double to) const {
    double v = 0;
    for (const TwinRow& r : read_twin_log(log)) {
      const double t = static_cast<double>(r.t_ns - fault_ns) * 1e-9;
      if (t >= from && t <= to) v = std::max(v, std::fabs(r.velocity));
    }
    return v;
  }
  Json finish() {
    EXPECT_EQ(wait_exit(robotd, 60), 0) << read_file(dir + "/robotd.err");
    ::kill(twins, SIGTERM);
    wait_exit(twins, 5);
    return JsonParser::parse(read_file(dir + "/report.json"));
  }
};
}  // namespace

TEST(RobotdReset, DriveFaultIsClearedOnlyByRobotResetThenTheMissionContinues) {
  FaultRun run;
  run.start("reset-cmd");
  if (HasFatalFailure()) return;
  run.sleep_until(0.5);
  const ProcessResult early = run.reset();  // the over-current is still there
  EXPECT_EQ(early.exit_code, 1) << early.out << early.err;
  EXPECT_NE(early.err.find("refused drive_fault"), std::string::npos) << early.err;
  run.sleep_until(3.0);  // the cause went at 2 s; nobody reset yet
  const ProcessResult ok = run.reset();
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("accepted"), std::string::npos) << ok.out;
  const Json j = run.finish();
  // The healthy drive quick-stopped too, and nothing moved until the accepted reset.
  EXPECT_EQ(run.max_speed(0.4, 2.9), 0.0);
  EXPECT_EQ(j.at("safety.drive_faults").num, 1.0);
  EXPECT_EQ(j.at("safety.resets_refused").num, 1.0);
  EXPECT_EQ(j.at("safety.resets_accepted").num, 1.0);
  EXPECT_GE(j.at("safety.motor_enable_drops").num, 1.0);
  EXPECT_TRUE(j.at("safety.motor_enable").b);
  EXPECT_EQ(j.at("base.emcy").num, 1.0);
  EXPECT_TRUE(j.at("mission.complete").b) << "the mission did not continue after the reset";
  EXPECT_NE(j.at("safety.state").str, "drive_fault_latched");
}

TEST(RobotdReset, DriveFaultIsClearedByTheResetButton) {
  // The operator presses the reset button (line RESET) at 6 s of scenario time, while the cause
  // persists (refused), and at 10 s, after it went (accepted). The fault comes at about 5 s.
  FaultRun run;
  run.start("reset-btn", [](std::string cfg) {
    const std::string io = "  debounce_ms: 20\n", sim = "sim:\n  seed: 1\n";
    if (cfg.find(io) == std::string::npos || cfg.find(sim) == std::string::npos) return std::string();
    cfg.insert(cfg.find(io) + io.size(), "  reset_line: RESET\n");
    cfg.insert(cfg.find(sim) + sim.size(), "  reset_events: [{at_s: 6.0}, {at_s: 10.0}]\n");
    return cfg;
  });
  if (HasFatalFailure()) return;
  const Json j = run.finish();
  EXPECT_EQ(run.max_speed(0.4, 4.5), 0.0);  // stopped from the fault until the accepted press
  EXPECT_GT(run.max_speed(5.5, 20.0), kHalfMetrePerSecondCounts);  // and driving again after it
  EXPECT_EQ(j.at("safety.drive_faults").num, 1.0);
  EXPECT_EQ(j.at("safety.resets_requested").num, 2.0);
  EXPECT_EQ(j.at("safety.resets_refused").num, 1.0);
  EXPECT_EQ(j.at("safety.resets_accepted").num, 1.0);
  EXPECT_TRUE(j.at("mission.complete").b);
}
