#include "tests/support/run_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace robot::test {

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

namespace {
// The directories this test process made, removed when it exits: left behind, the suite's runs
// filled the disk (5600 directories, 35 GB, over a few weeks of runs). ROBOT_KEEP_TEST_DIRS=1 keeps
// them for a look after a failure. Only the process that made them removes them (a forked child
// that fails to exec leaves by _exit, but a test that forks and returns must not take them).
struct TempDirs {
  pid_t owner = getpid();
  std::vector<std::string> dirs;
  ~TempDirs() {
    if (getpid() != owner || std::getenv("ROBOT_KEEP_TEST_DIRS")) return;
    for (const std::string& d : dirs) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }
};
TempDirs& temp_dirs() {
  static TempDirs t;
  return t;
}
}  // namespace

std::string make_temp_dir(const std::string& tag) {
  std::string t = "/tmp/robotd-test-" + tag + "-XXXXXX";
  char* d = mkdtemp(t.data());
  if (!d) return std::string("/tmp");
  temp_dirs().dirs.emplace_back(d);
  return std::string(d);
}

int spawn(const std::vector<std::string>& argv, const std::string& err_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* o = std::freopen(err_path.c_str(), "w", stdout);
    (void)o;
    ::dup2(STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execve(args[0], args.data(), environ);
    std::fprintf(stderr, "exec %s failed: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

int wait_exit(int pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ProcessResult run_process(const RunSpec& spec) {
  const std::string dir = make_temp_dir("proc");
  const std::string out_path = dir + "/out", err_path = dir + "/err";
  // Closed by the child's exec (CLOEXEC): the parent's clock starts when the program does, not
  // when fork returned (on a loaded machine the child may wait tens of ms before its exec).
  int exec_pipe[2] = {-1, -1};
  if (pipe2(exec_pipe, O_CLOEXEC) != 0) exec_pipe[0] = exec_pipe[1] = -1;
  const pid_t pid = fork();
  if (pid == 0) {
    if (exec_pipe[0] >= 0) close(exec_pipe[0]);
    FILE* o = std::freopen(out_path.c_str(), "w", stdout);
    FILE* e = std::freopen(err_path.c_str(), "w", stderr);
    (void)o;
    (void)e;
    for (const std::string& kv : spec.env) putenv(const_cast<char*>(kv.c_str()));
    std::vector<char*> args;
    for (const std::string& a : spec.argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execve(args[0], args.data(), environ);
    std::fprintf(stderr, "exec %s failed: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  ProcessResult r;
  if (exec_pipe[1] >= 0) {
    close(exec_pipe[1]);
    char c;
    while (read(exec_pipe[0], &c, 1) > 0) {
    }
    close(exec_pipe[0]);
  }
  const auto start = std::chrono::steady_clock::now();
  auto armed_at = start;
  bool armed = spec.signal_when_stderr_has.empty() && spec.signal_when_file.empty();
  bool signalled = false;
  int status = 0;
  while (true) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const auto now = std::chrono::steady_clock::now();
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - start).count();
    if (!armed) {
      // Time-based signals race the program's start-up on a loaded machine: wait for a sign of life.
      const bool err_ok = spec.signal_when_stderr_has.empty() || read_file(err_path).find(spec.signal_when_stderr_has) != std::string::npos;
      struct stat st {};
      const bool file_ok = spec.signal_when_file.empty() ||
                           (::stat(spec.signal_when_file.c_str(), &st) == 0 && st.st_size > spec.signal_when_file_bytes);
      if (err_ok && file_ok) {
        armed = true;
        armed_at = now;
      }
    }
    const auto since_armed = std::chrono::duration_cast<std::chrono::milliseconds>(now - armed_at).count();
    if (spec.signal_after_ms > 0 && armed && !signalled && since_armed >= spec.signal_after_ms) {
      kill(pid, spec.signal);
      signalled = true;
    }
    if (ms > spec.timeout_s * 1000) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.term_signal = WTERMSIG(status);
  r.out = read_file(out_path);
  r.err = read_file(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  rmdir(dir.c_str());
  return r;
}

std::string last_line(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace robot::test
