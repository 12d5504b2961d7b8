#pragma once
// Robot tests that run the drive twins in their own process (`robot hil-twins`): the twins' CSV
// log (t_ns,node,velocity,statusword,nmt_state,communication_losses on the monotonic clock), a
// robot file that points robotd at them, and the clock the log uses.
#include <sys/stat.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/run_process.hpp"

namespace robot::test {

inline long long monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

struct TwinRow {
  long long t_ns = 0;
  int node = 0;
  double velocity = 0;  // counts/s
  int statusword = 0;
  int nmt = 0;
  int losses = 0;
  bool fault() const { return (statusword & 0x4F) == 0x08; }
};

inline std::vector<TwinRow> read_twin_log(const std::string& path) {
  std::vector<TwinRow> rows;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    TwinRow r;
    if (std::sscanf(line.c_str(), "%lld,%d,%lf,%d,%d,%d", &r.t_ns, &r.node, &r.velocity, &r.statusword, &r.nmt, &r.losses) == 6)
      rows.push_back(r);
  }
  return rows;
}

inline bool file_exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

inline bool wait_for_file(const std::string& p, double seconds) {
  for (int i = 0; i < seconds * 100 && !file_exists(p); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return file_exists(p);
}

// app/config/hil.yaml with the CAN bus at `sock` (drives in another process) and `extra` appended.
inline std::string robot_file_with_external_drives(const std::string& sock, const std::string& extra = "") {
  std::string cfg = read_file(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  const std::string from = "interface: can0";
  const std::size_t at = cfg.find(from);
  if (at == std::string::npos) return {};
  cfg.replace(at, from.size(), "interface: unix:" + sock);
  return cfg + extra;
}

// Wheel 0.5 m/s on 0.1 m wheels: 5 rad/s x gear 20 x 4096 counts / 2 pi.
constexpr double kHalfMetrePerSecondCounts = 5.0 * 20.0 * 4096.0 / (2 * 3.141592653589793);

}  // namespace robot::test
