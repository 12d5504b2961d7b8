#pragma once
// The seam between the V4L2 driver and the kernel: the five calls a V4L2 capture client makes.
// SystemV4l2Io passes them to the kernel; hal_sim's V4l2Emulation answers them itself, so the
// driver's whole state machine runs in tests without a camera. Errors as the kernel gives them:
// -1 (MAP_FAILED for mmap) with errno set.
#include <sys/types.h>

#include <cstddef>

namespace robot::drivers::v4l2 {

class V4l2Io {
 public:
  virtual ~V4l2Io() = default;
  virtual int open(const char* path, int flags) noexcept = 0;
  virtual int close(int fd) noexcept = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) noexcept = 0;
  virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept = 0;
  virtual int munmap(void* addr, std::size_t length) noexcept = 0;
  // Waits up to timeout_ms for events on fd; the count of ready descriptors (0 or 1), -1 on error.
  virtual int poll(int fd, short events, int timeout_ms, short& revents) noexcept = 0;
};

// The kernel's /dev/videoN. ioctl retries on EINTR, as every V4L2 client must.
class SystemV4l2Io final : public V4l2Io {
 public:
  int open(const char* path, int flags) noexcept override;
  int close(int fd) noexcept override;
  int ioctl(int fd, unsigned long request, void* arg) noexcept override;
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept override;
  int munmap(void* addr, std::size_t length) noexcept override;
  int poll(int fd, short events, int timeout_ms, short& revents) noexcept override;
};

}  // namespace robot::drivers::v4l2
