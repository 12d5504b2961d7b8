#pragma once
// The running robotd's reset channel for `robot reset`: a UNIX datagram socket on which the
// housekeeping loop (not real-time) takes "reset" requests, counts them into the atomic the
// control loop watches, and answers each sender once the control loop has finished with it:
// "accepted state=ok" or "refused estop_pressed state=estop_latched". Non-blocking, no allocation
// after open().
#include <sys/socket.h>
#include <sys/un.h>

#include <atomic>
#include <cstdint>
#include <string>

#include "app/robotd/loop_messages.hpp"
#include "drivers/hal/time.hpp"

namespace robot::app {

// Where robotd listens and `robot reset` asks by default: $RUNTIME_DIRECTORY/control.sock under
// systemd (RuntimeDirectory=robotd: /run/robotd), else $XDG_RUNTIME_DIR/robotd.sock, else
// /tmp/robotd-UID.sock.
std::string default_control_socket_path();

class OperatorResetServer {
 public:
  OperatorResetServer() = default;
  ~OperatorResetServer() { close(); }
  OperatorResetServer(const OperatorResetServer&) = delete;
  OperatorResetServer& operator=(const OperatorResetServer&) = delete;

  // Binds at path (refuses to take over a socket another robotd still answers on); empty string
  // or what failed.
  std::string open(const std::string& path);
  void close();
  const std::string& path() const { return path_; }

  // Takes new requests and answers the finished ones; `requests` is what the control loop reads.
  void poll(hal::timestamp_ns now, const ControlSnapshot& snap, std::atomic<std::uint32_t>& requests) noexcept;

 private:
  struct Pending {
    bool used = false;
    sockaddr_un from{};
    socklen_t from_len = 0;
    std::uint32_t number = 0;
    hal::timestamp_ns deadline = 0;
  };
  void answer(Pending& p, const char* text) noexcept;
  int fd_ = -1;
  std::string path_;
  Pending pending_[8];
};

}  // namespace robot::app
