#include "app/robotd/operator_reset_server.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace robot::app {

std::string default_control_socket_path() {
  if (const char* d = std::getenv("RUNTIME_DIRECTORY"); d && *d) {
    std::string dir = d;
    if (const auto colon = dir.find(':'); colon != std::string::npos) dir.resize(colon);  // several: the first
    return dir + "/control.sock";
  }
  if (const char* x = std::getenv("XDG_RUNTIME_DIR"); x && *x) return std::string(x) + "/robotd.sock";
  return "/tmp/robotd-" + std::to_string(::getuid()) + ".sock";
}

namespace {
bool fill_address(const std::string& path, sockaddr_un& a) {
  if (path.empty() || path.size() >= sizeof a.sun_path) return false;
  a = {};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return true;
}
}  // namespace

std::string OperatorResetServer::open(const std::string& path) {
  close();
  sockaddr_un a;
  if (!fill_address(path, a)) return "control socket path '" + path + "' is empty or too long";
  // A socket file that still answers belongs to a running robotd: leave it alone.
  const int probe = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (probe >= 0) {
    const bool live = ::connect(probe, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
    ::close(probe);
    if (live) return "control socket " + path + " is in use by another robotd";
  }
  ::unlink(path.c_str());  // a stale file from a robotd that died
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return std::string("control socket: ") + std::strerror(errno);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const std::string err = "control socket " + path + ": " + std::strerror(errno);
    close();
    return err;
  }
  ::chmod(path.c_str(), 0660);  // the robotd group may reset; others may not
  path_ = path;
  return {};
}

void OperatorResetServer::close() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  if (!path_.empty()) ::unlink(path_.c_str());
  path_.clear();
}

void OperatorResetServer::answer(Pending& p, const char* text) noexcept {
  ::sendto(fd_, text, std::strlen(text), MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&p.from), p.from_len);
  p.used = false;
}

void OperatorResetServer::poll(hal::timestamp_ns now, const ControlSnapshot& snap, std::atomic<std::uint32_t>& requests) noexcept {
  if (fd_ < 0) return;
  for (int guard = 0; guard < 16; ++guard) {
    char buf[64];
    Pending in;
    in.from_len = sizeof in.from;
    const ssize_t n = ::recvfrom(fd_, buf, sizeof buf - 1, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&in.from), &in.from_len);
    if (n < 0) break;
    buf[n] = '\0';
    const bool is_reset = std::strncmp(buf, "reset", 5) == 0 && (buf[5] == '\0' || buf[5] == '\n');
    Pending* slot = nullptr;
    for (Pending& p : pending_)
      if (!p.used) slot = &p;
    if (!is_reset || in.from_len <= sizeof(sa_family_t)) {
      if (in.from_len > sizeof(sa_family_t)) {
        in.used = true;
        answer(in, "error: unknown request (send \"reset\")");
      }
      continue;
    }
    if (!slot) {
      in.used = true;
      answer(in, "error: busy, try again");
      continue;
    }
    *slot = in;
    slot->used = true;
    slot->number = requests.fetch_add(1, std::memory_order_acq_rel) + 1;
    slot->deadline = now + 3 * hal::kNsPerS;
  }
  for (Pending& p : pending_) {
    if (!p.used) continue;
    char text[128];
    if (static_cast<std::int32_t>(snap.external_resets_done - p.number) >= 0) {
      const bool accepted = snap.last_reset_refusal[0] == '\0';
      std::snprintf(text, sizeof text, "%s%s state=%s", accepted ? "accepted" : "refused ", accepted ? "" : snap.last_reset_refusal,
                    control::to_string(snap.safety_state));
      answer(p, text);
    } else if (now >= p.deadline) {
      answer(p, "error: the control loop did not answer");
    }
  }
}

}  // namespace robot::app
