#include "drivers/socketcan/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace robot::drivers::socketcan {

const char* to_string(BusState s) {
  switch (s) {
    case BusState::ErrorActive: return "error_active";
    case BusState::Warning: return "warning";
    case BusState::Passive: return "passive";
    case BusState::BusOff: return "bus_off";
  }
  return "unknown";
}

CanSocket::~CanSocket() { close(); }

void CanSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void CanSocket::adopt(int fd) noexcept {
  close();
  fd_ = fd;
}

hal::Status CanSocket::open(const char* interface) noexcept {
  close();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return hal::Status::Unavailable;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface, IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    ::close(fd);
    return hal::Status::Unavailable;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return hal::Status::Unavailable;
  }
  fd_ = fd;
  return hal::Status::Ok;
}

hal::Status CanSocket::set_filters(std::span<const std::uint32_t> ids) noexcept {
  if (ids.size() > sizeof filter_ / sizeof filter_[0]) return hal::Status::InvalidArgument;
  filters_ = ids.size();
  for (std::size_t i = 0; i < ids.size(); ++i) filter_[i] = ids[i];
  if (fd_ < 0 || ids.empty()) return hal::Status::Ok;
  can_filter f[32];
  for (std::size_t i = 0; i < ids.size(); ++i) {
    f[i].can_id = ids[i];
    f[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  // A descriptor that is not a CAN socket (socketpair) refuses the option: the software filter
  // below does the same job there.
  ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, f, static_cast<socklen_t>(ids.size() * sizeof(can_filter)));
  return hal::Status::Ok;
}

hal::Status CanSocket::enable_error_frames() noexcept {
  if (fd_ < 0) return hal::Status::NotConfigured;
  const can_err_mask_t mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask);
  return hal::Status::Ok;
}

bool CanSocket::accepted(std::uint32_t id) const noexcept {
  if (filters_ == 0) return true;
  for (std::size_t i = 0; i < filters_; ++i)
    if (filter_[i] == id) return true;
  return false;
}

void CanSocket::on_error_frame(std::uint32_t id, const std::uint8_t* data) noexcept {
  counters_.increment(Counter::ErrorFrames);
  if (id & CAN_ERR_BUSOFF) {
    bus_ = BusState::BusOff;
    counters_.increment(Counter::BusOff);
  }
  if (id & CAN_ERR_CRTL) {
    const std::uint8_t c = data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      if (bus_ != BusState::BusOff) bus_ = BusState::Passive;
      counters_.increment(Counter::Passive);
    } else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      if (bus_ == BusState::ErrorActive) bus_ = BusState::Warning;
      counters_.increment(Counter::Warning);
    } else if (c & CAN_ERR_CRTL_ACTIVE) {
      // The controller's error counters fell back below 96: the bus is healthy again (not after
      // bus-off, which only a restart ends).
      if (bus_ != BusState::BusOff) bus_ = BusState::ErrorActive;
      counters_.increment(Counter::BackToActive);
    }
  }
  if (id & CAN_ERR_RESTARTED) {
    bus_ = BusState::ErrorActive;
    counters_.increment(Counter::Restarted);
  }
}

hal::Status CanSocket::connect_unix(const char* path) noexcept {
  close();
  sockaddr_un addr{};
  if (std::strlen(path) >= sizeof addr.sun_path) return hal::Status::InvalidArgument;
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) return hal::Status::Unavailable;
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, path);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return hal::Status::Unavailable;
  }
  adopt(fd);
  return hal::Status::Ok;
}

hal::Status CanSocket::read(CanFrame& out) noexcept {
  if (fd_ < 0) return hal::Status::NotConfigured;
  for (int guard = 0; guard < 64; ++guard) {
    can_frame f{};
    const ssize_t n = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return hal::Status::NoData;
      if (errno == ENETDOWN) {
        counters_.increment(Counter::NetDown);
        return hal::Status::Unavailable;
      }
      return hal::Status::Fault;
    }
    if (n == 0) return hal::Status::Unavailable;  // the peer (a test's socketpair) closed
    if (static_cast<std::size_t>(n) != sizeof f || f.can_dlc > 8) {
      counters_.increment(Counter::Malformed);
      continue;
    }
    if (f.can_id & CAN_ERR_FLAG) {
      on_error_frame(f.can_id & CAN_ERR_MASK, f.data);
      continue;
    }
    const std::uint32_t id = f.can_id & ((f.can_id & CAN_EFF_FLAG) ? CAN_EFF_MASK : CAN_SFF_MASK);
    if (!accepted(id)) {
      counters_.increment(Counter::RxFiltered);
      continue;
    }
    out.id = id;
    out.extended = (f.can_id & CAN_EFF_FLAG) != 0;
    out.rtr = (f.can_id & CAN_RTR_FLAG) != 0;
    out.dlc = f.can_dlc;
    std::memcpy(out.data, f.data, 8);
    out.timestamp_ns = clock_.now();
    counters_.increment(Counter::Rx);
    return hal::Status::Ok;
  }
  return hal::Status::NoData;  // bounded work per call; the rest waits for the next cycle
}

hal::Status CanSocket::write(const CanFrame& in) noexcept {
  if (fd_ < 0) return hal::Status::NotConfigured;
  can_frame f{};
  f.can_id = in.id | (in.extended ? CAN_EFF_FLAG : 0u) | (in.rtr ? CAN_RTR_FLAG : 0u);
  f.can_dlc = in.dlc > 8 ? 8 : in.dlc;
  std::memcpy(f.data, in.data, 8);
  const ssize_t n = ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof f)) {
    counters_.increment(Counter::Tx);
    return hal::Status::Ok;
  }
  if (errno == ENOBUFS || errno == EAGAIN) {
    counters_.increment(Counter::TxNoBuffers);
    return hal::Status::Overflow;
  }
  if (errno == ENETDOWN || errno == EPIPE) {
    counters_.increment(Counter::NetDown);
    return hal::Status::Unavailable;
  }
  return hal::Status::Fault;
}

}  // namespace robot::drivers::socketcan
