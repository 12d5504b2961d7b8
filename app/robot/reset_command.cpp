#include "app/robot/reset_command.hpp"

#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/robotd/operator_reset_server.hpp"

namespace robot::app {

namespace {
const char* kUsage =
    "usage: robot reset [--socket PATH] [--json]\n"
    "  asks the running robotd to clear a latched e-stop or drive fault; refused while its cause persists.\n"
    "  PATH defaults to robotd's: $RUNTIME_DIRECTORY/control.sock, $XDG_RUNTIME_DIR/robotd.sock or\n"
    "  /tmp/robotd-UID.sock (under systemd: /run/robotd/control.sock). exit 0 accepted, 1 refused, 2 no answer\n";

int finish(bool json, const std::string& path, const std::string& outcome, const std::string& reply, int code) {
  if (json) {
    std::printf("{\"socket\": \"%s\", \"outcome\": \"%s\", \"reply\": \"%s\"}\n", path.c_str(), outcome.c_str(), reply.c_str());
  } else {
    std::fprintf(code == 0 ? stdout : stderr, "robot reset: %s\n", reply.c_str());
  }
  return code;
}
}  // namespace

int reset_command(int argc, char** argv) {
  std::string path;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--socket" && i + 1 < argc) {
      path = argv[++i];
    } else if (a == "--json") {
      json = true;
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "robot reset: unexpected argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (path.empty()) path = default_control_socket_path();
  sockaddr_un to{};
  if (path.size() >= sizeof to.sun_path) return finish(json, path, "error", "socket path too long", 2);
  to.sun_family = AF_UNIX;
  std::memcpy(to.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return finish(json, path, "error", std::strerror(errno), 2);
  // An autobound (abstract) address, so that robotd can answer.
  sockaddr_un self{};
  self.sun_family = AF_UNIX;
  timeval tv{5, 0};
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&self), sizeof(sa_family_t)) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) {
    const std::string err = std::strerror(errno);
    ::close(fd);
    return finish(json, path, "error", err, 2);
  }
  if (::sendto(fd, "reset", 5, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 5) {
    const std::string err = std::string("no robotd at ") + path + ": " + std::strerror(errno);
    ::close(fd);
    return finish(json, path, "no_daemon", err, 2);
  }
  char buf[256];
  const ssize_t n = ::recv(fd, buf, sizeof buf - 1, 0);
  ::close(fd);
  if (n <= 0) return finish(json, path, "no_answer", "robotd at " + path + " did not answer within 5 s", 2);
  buf[n] = '\0';
  const std::string reply = buf;
  if (reply.rfind("accepted", 0) == 0) return finish(json, path, "accepted", reply, 0);
  if (reply.rfind("refused", 0) == 0) return finish(json, path, "refused", reply, 1);
  return finish(json, path, "error", reply, 2);
}

}  // namespace robot::app
