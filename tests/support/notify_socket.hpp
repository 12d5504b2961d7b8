#pragma once
// A bound AF_UNIX datagram socket standing in for systemd's NOTIFY_SOCKET during a test.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "tests/support/run_process.hpp"

namespace robot::test {

class NotifySocket {
 public:
  NotifySocket() : path_(make_temp_dir("notify") + "/notify.sock") {
    fd_ = socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path_.c_str(), sizeof addr.sun_path - 1);
    bound_ = fd_ >= 0 && bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    if (bound_) setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  ~NotifySocket() {
    unsetenv("NOTIFY_SOCKET");
    if (fd_ >= 0) close(fd_);
    unlink(path_.c_str());
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  bool bound() const { return bound_; }
  // The next datagram, or "" if none is waiting.
  std::string receive() {
    char buf[256] = {};
    const ssize_t n = recv(fd_, buf, sizeof buf - 1, MSG_DONTWAIT);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
  // Drains the socket, counting datagrams equal to `text`.
  int count(const std::string& text) {
    int n = 0;
    for (std::string m = receive(); !m.empty(); m = receive()) n += m == text;
    return n;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

}  // namespace robot::test
