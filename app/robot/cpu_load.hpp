#pragma once
// A load on every core for `robot rt-check`: one spinning thread per online CPU, pinned to it, at
// normal scheduling — what a busy estimator, a compiler or a stuck process does to the robot PC.
#include <atomic>
#include <thread>
#include <vector>

namespace robot::app {

class CpuLoad {
 public:
  CpuLoad() = default;
  CpuLoad(const CpuLoad&) = delete;
  CpuLoad& operator=(const CpuLoad&) = delete;
  ~CpuLoad() { stop(); }

  // Starts one busy thread per online CPU; returns how many run.
  int start();
  void stop();
  int threads() const { return static_cast<int>(threads_.size()); }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace robot::app
