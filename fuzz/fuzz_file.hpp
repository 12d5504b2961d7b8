#pragma once
// For fuzz targets whose parser takes a path: the input as a file. A memfd (no disk I/O), opened by
// the parser through /proc/self/fd/N like any regular file; rewritten for every input.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace robot::fuzz {

inline const std::string& input_as_file(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("fuzz_input", MFD_CLOEXEC);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (fd < 0 || ftruncate(fd, 0) != 0) std::abort();
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  return path;
}

}  // namespace robot::fuzz
