// A signal at any instant stops robotd the normal way: zero command to the base, a complete
// recording and report, exit 0. Signals are blocked from the executable's pre-init on and taken by
// one thread, so even a SIGTERM during start-up (libraries loading, the world being built) waits
// for it. SIGHUP is a stop; SIGPIPE and a closed stdout are not fatal.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <string>

#include "tests/support/run_process.hpp"

using namespace robot::test;

namespace {
ProcessResult run_with_signal(const std::string& dir, int sig, int after_ms, bool realtime) {
  RunSpec spec;
  spec.argv = {ROBOTD_BIN, "--sim", "square", "--duration", "20", "--record", dir + "/run.mcap", "--report", dir, "--quiet"};
  if (realtime) spec.argv.push_back("--realtime");
  spec.signal = sig;
  spec.signal_after_ms = after_ms;
  spec.timeout_s = 60;
  return run_process(spec);
}

void expect_clean_stop(const ProcessResult& p, const std::string& dir, const std::string& what) {
  EXPECT_EQ(p.term_signal, 0) << what << " killed robotd\n" << p.err;
  EXPECT_EQ(p.exit_code, 0) << what << "\n" << p.err;
  EXPECT_NE(p.err.find("zero command sent to the base"), std::string::npos) << what << "\n" << p.err;
  const ProcessResult info = run_args({ROBOT_BIN, "info", dir + "/run.mcap", "--json"});
  EXPECT_EQ(info.exit_code, 0) << what << ": the recording is not readable\n" << info.err;
  EXPECT_NE(read_file(dir + "/report.json").find("\"zero_command_sent_at_stop\": true"), std::string::npos) << what;
}
}  // namespace

TEST(RobotdSignals, SigtermAtAnyInstantOfStartUpStopsCleanly) {
  for (int ms : {10, 50, 100, 200}) {
    const std::string dir = make_temp_dir("sigterm");
    ProcessResult p = run_with_signal(dir, SIGTERM, ms, /*realtime=*/true);
    // Before robotd's first instruction (its pre-init) the kernel and the dynamic loader run:
    // about 3 ms on a quiet machine here, up to ~10 ms when every core is busy (measured with the
    // other tests running). No program can take a signal in that window, so at 10 ms a kill while
    // the machine is loaded is retried, twice at most; the later times are never retried.
    for (int retry = 0; ms == 10 && p.term_signal == SIGTERM && retry < 2; ++retry) {
      std::printf("[ signals ] SIGTERM at 10 ms arrived before robotd's pre-init (loaded machine); again\n");
      p = run_with_signal(dir, SIGTERM, ms, /*realtime=*/true);
    }
    expect_clean_stop(p, dir, "SIGTERM at " + std::to_string(ms) + " ms");
  }
}

TEST(RobotdSignals, SighupAndSigpipeMidRunAreHandled) {
  {
    const std::string dir = make_temp_dir("sighup");
    const ProcessResult p = run_with_signal(dir, SIGHUP, 1500, /*realtime=*/true);
    expect_clean_stop(p, dir, "SIGHUP mid-run");
    EXPECT_NE(p.err.find("on signal"), std::string::npos) << p.err;
  }
  {
    // SIGPIPE is ignored: the run goes on to its end (2 s here) and finishes normally.
    const std::string dir = make_temp_dir("sigpipe");
    RunSpec spec;
    spec.argv = {ROBOTD_BIN, "--sim", "square", "--duration", "2", "--realtime", "--record", dir + "/run.mcap", "--report", dir, "--quiet"};
    spec.signal = SIGPIPE;
    spec.signal_after_ms = 800;
    const ProcessResult p = run_process(spec);
    expect_clean_stop(p, dir, "SIGPIPE mid-run");
  }
}

TEST(RobotdSignals, StatusLinesIntoAClosedPipeDoNotKillIt) {
  // stdout and stderr into a pipe whose reader has gone: every write is EPIPE.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const std::string dir = make_temp_dir("epipe");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    const std::string rec = dir + "/run.mcap";
    execl(ROBOTD_BIN, ROBOTD_BIN, "--sim", "square", "--duration", "3", "--realtime", "--record", rec.c_str(), nullptr);
    _exit(127);
  }
  close(fds[0]);
  close(fds[1]);
  EXPECT_EQ(wait_exit(pid, 30), 0);
  EXPECT_EQ(run_args({ROBOT_BIN, "info", dir + "/run.mcap"}).exit_code, 0);
}
