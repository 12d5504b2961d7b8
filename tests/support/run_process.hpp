#pragma once
// Runs a program for integration tests: captures stdout/stderr, optional signal after a delay.
#include <string>
#include <vector>

namespace robot::test {

struct ProcessResult {
  int exit_code = -1;   // -1 if killed by a signal
  int term_signal = 0;
  std::string out;
  std::string err;
};

struct RunSpec {
  std::vector<std::string> argv;
  std::vector<std::string> env;  // extra NAME=VALUE entries
  int signal_after_ms = 0;       // 0: none (counted from when the conditions below are met)
  int signal = 15;
  int timeout_s = 120;
  std::string signal_when_stderr_has;  // wait for this text on stderr before counting signal_after_ms
  std::string signal_when_file;        // ... and/or for this file to grow past signal_when_file_bytes
  long long signal_when_file_bytes = 0;
};

ProcessResult run_process(const RunSpec& spec);
// Starts a program in the background (stdout and stderr to err_path); returns its pid or -1.
int spawn(const std::vector<std::string>& argv, const std::string& err_path);
// Waits up to timeout_s for pid to end; its exit code, 128 + signal, or -1 if still running.
int wait_exit(int pid, double timeout_s);
inline ProcessResult run_args(const std::vector<std::string>& argv) {
  RunSpec s;
  s.argv = argv;
  return run_process(s);
}
std::string read_file(const std::string& path);
// The last line of a command's output (where `--json` puts its object).
std::string last_line(const std::string& s);
std::string make_temp_dir(const std::string& tag);
void write_file(const std::string& path, const std::string& text);

}  // namespace robot::test
