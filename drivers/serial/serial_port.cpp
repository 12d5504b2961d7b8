#include "drivers/serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace robot::drivers::serial {

namespace {
speed_t to_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}
}  // namespace

bool SerialPort::baud_supported(int baud) { return to_speed(baud) != B0; }

hal::Status SerialPort::open(const std::string& path, int baud) noexcept {
  close();
  path_ = path;
  baud_ = baud;
  if (!baud_supported(baud)) {
    std::snprintf(error_, sizeof error_, "baud rate %d not supported", baud);
    return hal::Status::InvalidArgument;
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    std::snprintf(error_, sizeof error_, "%s: %s", path.c_str(), std::strerror(errno));
    counters_.increment(Counter::OpenFailures);
    return hal::Status::Unavailable;
  }
  ioctl(fd_, TIOCEXCL);  // no second process on the same port (fails harmlessly on a pty)
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    std::snprintf(error_, sizeof error_, "%s: not a terminal: %s", path.c_str(), std::strerror(errno));
    close();
    counters_.increment(Counter::OpenFailures);
    return hal::Status::Unavailable;
  }
  cfmakeraw(&tio);  // 8 data bits, no parity, no echo, no line discipline
  tio.c_cflag &= static_cast<tcflag_t>(~(CSTOPB | CRTSCTS));
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, to_speed(baud));
  cfsetospeed(&tio, to_speed(baud));
  if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
    std::snprintf(error_, sizeof error_, "%s: cannot configure: %s", path.c_str(), std::strerror(errno));
    close();
    counters_.increment(Counter::OpenFailures);
    return hal::Status::Fault;
  }
  tcflush(fd_, TCIOFLUSH);
  counters_.increment(Counter::Opens);
  error_[0] = '\0';
  return hal::Status::Ok;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

hal::Status SerialPort::read(std::uint8_t* buf, std::size_t cap, std::size_t& n, int timeout_ms) noexcept {
  n = 0;
  if (fd_ < 0) return hal::Status::Unavailable;
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return hal::Status::Timeout;
  if (r < 0) {
    if (errno == EINTR) return hal::Status::Timeout;
    counters_.increment(Counter::ReadErrors);
    return hal::Status::Fault;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    // Data may still be queued before the hang-up; take it, then report the loss next time.
    const ssize_t got = ::read(fd_, buf, cap);
    if (got > 0) {
      n = static_cast<std::size_t>(got);
      return hal::Status::Ok;
    }
    std::snprintf(error_, sizeof error_, "%s: device went away", path_.c_str());
    counters_.increment(Counter::Disconnects);
    close();
    return hal::Status::Unavailable;
  }
  const ssize_t got = ::read(fd_, buf, cap);
  if (got > 0) {
    n = static_cast<std::size_t>(got);
    return hal::Status::Ok;
  }
  if (got == 0 || errno == EIO || errno == ENXIO || errno == ENODEV) {
    counters_.increment(Counter::Disconnects);
    close();
    return hal::Status::Unavailable;
  }
  if (errno == EAGAIN || errno == EINTR) return hal::Status::Timeout;
  counters_.increment(Counter::ReadErrors);
  return hal::Status::Fault;
}

hal::Status SerialPort::write(const std::uint8_t* data, std::size_t n) noexcept {
  if (fd_ < 0) return hal::Status::Unavailable;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno == EAGAIN) {
      counters_.increment(Counter::WriteErrors);
      return hal::Status::Overflow;
    }
    counters_.increment(Counter::WriteErrors);
    if (errno == EIO || errno == ENXIO || errno == ENODEV) {
      counters_.increment(Counter::Disconnects);
      close();
      return hal::Status::Unavailable;
    }
    return hal::Status::Fault;
  }
  return hal::Status::Ok;
}

}  // namespace robot::drivers::serial
