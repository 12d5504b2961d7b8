#pragma once
// Aravis's fake GigE Vision camera (aravis-tools) as a child process on loopback, for the driver's
// integration tests. It always listens on 127.0.0.1:3956, so the tests that start it share one
// ctest RESOURCE_LOCK (arv_fake_gv_camera).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "tests/support/run_process.hpp"

namespace robot::test {

inline std::string find_fake_gv_camera() {
  for (const char* dir : {"/usr/bin", "/usr/local/bin"}) {
    const std::string p = std::string(dir) + "/arv-fake-gv-camera-0.8";
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

class FakeGvCamera {
 public:
  explicit FakeGvCamera(std::string log) : log_(std::move(log)) {}
  ~FakeGvCamera() { kill_now(); }
  bool start() {
    const std::string exe = find_fake_gv_camera();
    if (exe.empty()) return false;
    pid_ = spawn({exe, "-i", "127.0.0.1"}, log_);
    return pid_ > 0;
  }
  // SIGKILL: the camera vanishes mid-stream without a word, as a camera losing power would.
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    wait_exit(pid_, 5);
    pid_ = -1;
  }
  bool running() const { return pid_ > 0; }

 private:
  std::string log_;
  int pid_ = -1;
};

}  // namespace robot::test
