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
  int signal_after_ms = 0;       // 0: none
  int signal = 15;
  int timeout_s = 120;
};

ProcessResult run_process(const RunSpec& spec);
inline ProcessResult run_args(const std::vector<std::string>& argv) {
  RunSpec s;
  s.argv = argv;
  return run_process(s);
}
std::string read_file(const std::string& path);
std::string make_temp_dir(const std::string& tag);
void write_file(const std::string& path, const std::string& text);

}  // namespace robot::test
