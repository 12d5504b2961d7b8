#include "drivers/v4l2/v4l2_io.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

namespace robot::drivers::v4l2 {

int SystemV4l2Io::open(const char* path, int flags) noexcept { return ::open(path, flags); }
int SystemV4l2Io::close(int fd) noexcept { return ::close(fd); }
int SystemV4l2Io::ioctl(int fd, unsigned long request, void* arg) noexcept {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}
void* SystemV4l2Io::mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept {
  return ::mmap(nullptr, length, prot, flags, fd, offset);
}
int SystemV4l2Io::munmap(void* addr, std::size_t length) noexcept { return ::munmap(addr, length); }
int SystemV4l2Io::poll(int fd, short events, int timeout_ms, short& revents) noexcept {
  pollfd p{fd, events, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  revents = p.revents;
  return r;
}

}  // namespace robot::drivers::v4l2
