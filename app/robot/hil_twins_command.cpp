#include "app/robot/hil_twins_command.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/hal/clock.hpp"
#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::app {

namespace {
const char* kUsage =
    "usage: robot hil-twins --socket PATH [--nodes 1,2] [--log FILE.csv] [--seconds S]\n"
    "                       [--fault-at S --fault-node N [--fault-code 0x2310] [--fault-hold S]]\n"
    "                       [--reboot-at S --reboot-node N] [--vendor-id ID] [--product-code CODE]\n"
    "  CiA 402 drive twins on a CAN bus served at PATH (UNIX seqpacket, struct can_frame records);\n"
    "  robotd connects with `canopen.interface: unix:PATH`. --log writes t_ns,node,velocity,statusword,\n"
    "  nmt_state,communication_losses every 2 ms (monotonic clock). Runs until SIGINT/SIGTERM or S seconds.\n"
    "  --fault-at: node N faults (EMCY code, error register 1) S seconds after the first master connected;\n"
    "  its cause persists for --fault-hold seconds (default 0: a fault reset clears it at once).\n"
    "  --reboot-at: node N power-cycles S seconds after the first master connected (factory objects,\n"
    "  boot-up message, pre-operational). --vendor-id / --product-code: the identity every node reports\n"
    "  in 0x1018 (default the twins' own, 0x52425444 / 0x00000402).\n";

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

bool parse_nodes(const std::string& s, std::vector<std::uint8_t>& out) {
  std::size_t at = 0;
  while (at <= s.size()) {
    const std::size_t comma = s.find(',', at);
    const std::string part = s.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    const long v = std::strtol(part.c_str(), &end, 10);
    if (part.empty() || *end || v < 1 || v > 127) return false;
    out.push_back(static_cast<std::uint8_t>(v));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return !out.empty();
}

// Listens at path; -1 and `why` if it cannot. Only a stale socket (nobody listening) is replaced:
// never a user's file, never another hil-twins' live bus.
int listen_at(const std::string& path, std::string& why) {
  sockaddr_un addr{};
  if (path.size() >= sizeof addr.sun_path) {
    why = "the path is longer than " + std::to_string(sizeof addr.sun_path - 1) + " characters";
    return -1;
  }
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, path.c_str());
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      why = "it exists and is not a socket (left alone)";
      return -1;
    }
    const int probe = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    const bool live = probe >= 0 && ::connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
    if (probe >= 0) ::close(probe);
    if (live) {
      why = "another process serves a bus there";
      return -1;
    }
    ::unlink(path.c_str());  // stale: its server died
  }
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0 || ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 2) != 0) {
    why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    return -1;
  }
  return fd;
}
}  // namespace

int hil_twins_command(int argc, char** argv) {
  std::string socket_path, log_path;
  std::vector<std::uint8_t> nodes;
  double seconds = 0;
  double fault_at = -1, fault_hold = 0, reboot_at = -1;
  int fault_node = 0, reboot_node = 0;
  unsigned long vendor_id = sim::kTwinVendorId, product_code = sim::kTwinProductCode;
  unsigned long fault_code = 0x2310;  // over-current
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "robot hil-twins: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--socket") {
      socket_path = value();
    } else if (a == "--log") {
      log_path = value();
    } else if (a == "--nodes") {
      if (!parse_nodes(value(), nodes)) {
        std::fprintf(stderr, "robot hil-twins: --nodes: a comma-separated list of node IDs 1..127\n");
        return 2;
      }
    } else if (a == "--seconds") {
      char* end = nullptr;
      const std::string v = value();
      seconds = std::strtod(v.c_str(), &end);
      if (*end || !(seconds > 0)) {
        std::fprintf(stderr, "robot hil-twins: --seconds: '%s' is not a positive number\n", v.c_str());
        return 2;
      }
    } else if (a == "--fault-at" || a == "--fault-hold" || a == "--fault-node" || a == "--fault-code") {
      const std::string v = value();
      char* end = nullptr;
      const double d = a == "--fault-code" ? static_cast<double>(std::strtoul(v.c_str(), &end, 0)) : std::strtod(v.c_str(), &end);
      if (*end || !(d >= 0) || (a == "--fault-node" && (d < 1 || d > 127)) || (a == "--fault-code" && d > 0xFFFF)) {
        std::fprintf(stderr, "robot hil-twins: %s: '%s' is out of range\n", a.c_str(), v.c_str());
        return 2;
      }
      if (a == "--fault-at") fault_at = d;
      if (a == "--fault-hold") fault_hold = d;
      if (a == "--fault-node") fault_node = static_cast<int>(d);
      if (a == "--fault-code") fault_code = static_cast<unsigned long>(d);
    } else if (a == "--reboot-at" || a == "--reboot-node") {
      const std::string v = value();
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (*end || !(d >= 0) || (a == "--reboot-node" && (d < 1 || d > 127 || d != static_cast<int>(d)))) {
        std::fprintf(stderr, "robot hil-twins: %s: '%s' is out of range\n", a.c_str(), v.c_str());
        return 2;
      }
      if (a == "--reboot-at") reboot_at = d;
      if (a == "--reboot-node") reboot_node = static_cast<int>(d);
    } else if (a == "--vendor-id" || a == "--product-code") {
      const std::string v = value();
      char* end = nullptr;
      errno = 0;
      const unsigned long long id = std::strtoull(v.c_str(), &end, 0);
      if (v.empty() || *end || errno != 0 || id > 0xFFFFFFFFull || v[0] == '-') {
        std::fprintf(stderr, "robot hil-twins: %s: '%s' is not a 32-bit number\n", a.c_str(), v.c_str());
        return 2;
      }
      (a == "--vendor-id" ? vendor_id : product_code) = static_cast<unsigned long>(id);
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "robot hil-twins: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (socket_path.empty()) {
    std::fprintf(stderr, "robot hil-twins: --socket PATH is required\n%s", kUsage);
    return 2;
  }
  if (nodes.empty()) nodes = {1, 2};
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (nodes[i] == nodes[j]) {
        std::fprintf(stderr, "robot hil-twins: --nodes: node %u given twice (one bus, one node per ID)\n", nodes[i]);
        return 2;
      }
  if (fault_node != 0 && std::find(nodes.begin(), nodes.end(), static_cast<std::uint8_t>(fault_node)) == nodes.end()) {
    std::fprintf(stderr, "robot hil-twins: --fault-node %d is not one of --nodes\n", fault_node);
    return 2;
  }
  if ((fault_at >= 0) != (fault_node != 0)) {
    std::fprintf(stderr, "robot hil-twins: --fault-at and --fault-node go together\n");
    return 2;
  }
  if ((reboot_at >= 0) != (reboot_node != 0)) {
    std::fprintf(stderr, "robot hil-twins: --reboot-at and --reboot-node go together\n");
    return 2;
  }
  if (reboot_node != 0 && std::find(nodes.begin(), nodes.end(), static_cast<std::uint8_t>(reboot_node)) == nodes.end()) {
    std::fprintf(stderr, "robot hil-twins: --reboot-node %d is not one of --nodes\n", reboot_node);
    return 2;
  }
  std::FILE* log = nullptr;
  if (!log_path.empty() && !(log = std::fopen(log_path.c_str(), "w"))) {
    std::fprintf(stderr, "robot hil-twins: cannot write %s: %s\n", log_path.c_str(), std::strerror(errno));
    return 2;
  }
  std::string why;
  const int listener = listen_at(socket_path, why);
  if (listener < 0) {
    std::fprintf(stderr, "robot hil-twins: cannot serve a bus at %s: %s\n", socket_path.c_str(), why.c_str());
    return 2;
  }
  struct stat own {};
  ::stat(socket_path.c_str(), &own);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  // The twins exist before any master connects, as powered drives do. Until robotd connects they
  // have no descriptor (-1): what they send then (boot-up, heartbeats) reaches nobody, as on a bus
  // with no other node listening.
  sim::Cia402DriveTwin twins(-1, nodes);
  for (std::uint8_t n : nodes) twins.set_identity(n, static_cast<std::uint32_t>(vendor_id), static_cast<std::uint32_t>(product_code));
  if (log) std::fprintf(log, "t_ns,node,velocity,statusword,nmt_state,communication_losses\n");
  std::fprintf(stderr, "robot hil-twins: drives %zu at %s\n", nodes.size(), socket_path.c_str());
  hal::MonotonicClock clock;
  const hal::timestamp_ns start = clock.now();
  const hal::timestamp_ns end = seconds > 0 ? start + hal::from_seconds(seconds) : INT64_MAX;
  hal::timestamp_ns next = start, next_log = start;
  int connections = 0;
  hal::timestamp_ns first_connection = -1;
  enum class Fault { Pending, Held, Done } fault = fault_at >= 0 ? Fault::Pending : Fault::Done;
  while (!g_stop.load() && next < end) {
    // A new master (robotd started or restarted) takes over the bus; the drives keep their state.
    const int fd = ::accept4(listener, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      twins.attach(fd);
      ++connections;
      if (first_connection < 0) first_connection = clock.now();
    }
    const hal::timestamp_ns now = clock.now();
    // Woken far beyond its 1 ms tick, this process was not running (see skip_unobserved()).
    constexpr hal::duration_ns kOwnStall = 20 * hal::kNsPerMs;
    if (now - next > kOwnStall) twins.skip_unobserved(now - next);
    if (fault != Fault::Done && first_connection >= 0) {
      const double t = hal::to_seconds(now - first_connection);
      const auto node = static_cast<std::uint8_t>(fault_node);
      if (fault == Fault::Pending && t >= fault_at) {
        twins.inject_fault(node, static_cast<std::uint16_t>(fault_code), /*held=*/true);
        std::fprintf(stderr, "robot hil-twins: node %d faulted (EMCY 0x%04lx) at %.2f s\n", fault_node, fault_code, t);
        fault = Fault::Held;
      }
      if (fault == Fault::Held && t >= fault_at + fault_hold) {
        twins.release_fault(node);
        fault = Fault::Done;
      }
    }
    if (reboot_at >= 0 && first_connection >= 0 && hal::to_seconds(now - first_connection) >= reboot_at) {
      twins.reboot(static_cast<std::uint8_t>(reboot_node));
      std::fprintf(stderr, "robot hil-twins: node %d rebooted at %.2f s\n", reboot_node, hal::to_seconds(now - first_connection));
      reboot_at = -1;
    }
    twins.step(now);
    if (log && now >= next_log) {
      for (std::uint8_t n : nodes)
        std::fprintf(log, "%lld,%u,%d,%u,%u,%d\n", static_cast<long long>(now), n, twins.velocity(n), twins.statusword(n),
                     twins.nmt_state(n), twins.communication_losses(n));
      std::fflush(log);
      next_log = now + 2 * hal::kNsPerMs;
    }
    next += hal::kNsPerMs;  // 1 kHz
    timespec ts{static_cast<time_t>(next / hal::kNsPerS), static_cast<long>(next % hal::kNsPerS)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop.load()) {
    }
  }
  ::close(listener);
  struct stat now_there {};
  if (::stat(socket_path.c_str(), &now_there) == 0 && now_there.st_ino == own.st_ino && now_there.st_dev == own.st_dev)
    ::unlink(socket_path.c_str());  // ours, still: remove it (never another's that replaced it)
  if (log) std::fclose(log);
  std::fprintf(stderr, "robot hil-twins: stopped after %d connection(s); descheduled beyond 20 ms %llu time(s)\n", connections,
               static_cast<unsigned long long>(twins.own_stalls()));
  return 0;
}

}  // namespace robot::app
