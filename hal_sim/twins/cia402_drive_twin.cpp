#include "hal_sim/twins/cia402_drive_twin.hpp"

#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace robot::sim {

Cia402DriveTwin::Cia402DriveTwin(int bus_fd, std::vector<std::uint8_t> nodes) : fd_(bus_fd) {
  for (std::uint8_t id : nodes) {
    Node n;
    n.id = id;
    nodes_.push_back(n);
  }
  for (const Node& n : nodes_) {
    const std::uint8_t boot = 0x00;  // boot-up message
    send(0x700u + n.id, &boot, 1);
  }
}

Cia402DriveTwin::~Cia402DriveTwin() {
  if (fd_ >= 0) ::close(fd_);
}

Cia402DriveTwin::Node* Cia402DriveTwin::node(std::uint8_t id) {
  for (Node& n : nodes_)
    if (n.id == id) return &n;
  return nullptr;
}
const Cia402DriveTwin::Node* Cia402DriveTwin::node(std::uint8_t id) const {
  for (const Node& n : nodes_)
    if (n.id == id) return &n;
  return nullptr;
}

void Cia402DriveTwin::send(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc) {
  can_frame f{};
  f.can_id = id;
  f.can_dlc = dlc;
  if (dlc) std::memcpy(f.data, data, dlc);
  const ssize_t n = ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
  (void)n;
}

std::uint16_t Cia402DriveTwin::statusword_of(const Node& n) const {
  std::uint16_t sw = 0x0200;  // remote
  switch (n.power) {
    case Power::SwitchOnDisabled: sw |= 0x0040; break;
    case Power::ReadyToSwitchOn: sw |= 0x0021; break;
    case Power::SwitchedOn: sw |= 0x0023; break;
    case Power::OperationEnabled: sw |= 0x0027; break;
    case Power::QuickStop: sw |= 0x0007; break;
    case Power::Fault: sw |= 0x0008; break;
  }
  if (n.power == Power::OperationEnabled && n.velocity == n.target_velocity) sw |= 0x0400;  // target reached
  return sw;
}

void Cia402DriveTwin::on_controlword(Node& n, std::uint16_t cw) {
  const std::uint16_t prev = n.controlword;
  n.controlword = cw;
  if (n.power == Power::Fault) {
    if ((cw & 0x80) && !(prev & 0x80)) n.power = Power::SwitchOnDisabled;  // fault reset on the rising edge
    return;
  }
  if ((cw & 0x02) == 0) {  // disable voltage
    n.power = Power::SwitchOnDisabled;
    return;
  }
  if ((cw & 0x07) == 0x02 && n.power == Power::OperationEnabled) {  // quick stop
    n.power = Power::QuickStop;
    return;
  }
  if ((cw & 0x87) == 0x06) {
    n.power = Power::ReadyToSwitchOn;
  } else if ((cw & 0x8F) == 0x07 && (n.power == Power::ReadyToSwitchOn || n.power == Power::OperationEnabled)) {
    n.power = Power::SwitchedOn;
  } else if ((cw & 0x8F) == 0x0F && (n.power == Power::SwitchedOn || n.power == Power::OperationEnabled)) {
    n.power = Power::OperationEnabled;
  }
}

void Cia402DriveTwin::on_sdo(Node& n, const std::uint8_t* d) {
  const std::uint16_t index = static_cast<std::uint16_t>(d[1] | (d[2] << 8));
  const std::uint8_t sub = d[3];
  std::uint8_t r[8] = {0, d[1], d[2], d[3], 0, 0, 0, 0};
  auto abort = [&](std::uint32_t code) {
    r[0] = 0x80;
    std::memcpy(r + 4, &code, 4);
    send(0x580u + n.id, r, 8);
  };
  std::uint32_t value = 0;
  std::memcpy(&value, d + 4, 4);
  const std::uint8_t cmd = d[0];
  if ((cmd & 0xE0) == 0x20) {  // download (write)
    if (!(cmd & 0x02)) return abort(0x05040001);  // only expedited
    switch (index) {
      case 0x1017: n.heartbeat_ms = static_cast<std::uint16_t>(value); break;
      case 0x6040: on_controlword(n, static_cast<std::uint16_t>(value)); break;
      case 0x6060: n.mode = static_cast<std::int8_t>(value); break;
      case 0x60FF: n.target_velocity = static_cast<std::int32_t>(value); break;
      case 0x1400: case 0x1401: case 0x1600: case 0x1601: case 0x1800: case 0x1801: case 0x1A00: case 0x1A01:
        break;  // PDO communication/mapping parameters: accepted (the twin's mapping is fixed)
      case 0x1000: case 0x6041: case 0x6064: case 0x606C: return abort(0x06010002);  // read-only
      default: return abort(0x06020000);
    }
    r[0] = 0x60;
    send(0x580u + n.id, r, 8);
    return;
  }
  if ((cmd & 0xE0) == 0x40) {  // upload (read)
    std::uint32_t v = 0;
    std::uint8_t size = 4;
    switch (index) {
      case 0x1000: v = 0x00020192; break;
      case 0x1017: v = n.heartbeat_ms; size = 2; break;
      case 0x6041: v = statusword_of(n); size = 2; break;
      case 0x6061: v = static_cast<std::uint8_t>(n.mode); size = 1; break;
      case 0x6064: v = static_cast<std::uint32_t>(static_cast<std::int32_t>(n.position)); break;
      case 0x606C: v = static_cast<std::uint32_t>(n.velocity); break;
      default: return abort(0x06020000);
    }
    (void)sub;
    r[0] = static_cast<std::uint8_t>(0x43 | ((4 - size) << 2));
    std::memcpy(r + 4, &v, 4);
    send(0x580u + n.id, r, 8);
    return;
  }
  abort(0x05040001);
}

void Cia402DriveTwin::on_frame(std::uint32_t id, const std::uint8_t* d, std::uint8_t dlc, hal::timestamp_ns) {
  if (id == 0x000 && dlc >= 2) {  // NMT
    for (Node& n : nodes_) {
      if (d[1] != 0 && d[1] != n.id) continue;
      switch (d[0]) {
        case 0x01: n.nmt = 0x05; break;
        case 0x02: n.nmt = 0x04; break;
        case 0x80: n.nmt = 0x7F; break;
        case 0x81:
        case 0x82: {
          n.nmt = 0x7F;
          const std::uint8_t boot = 0x00;
          send(0x700u + n.id, &boot, 1);
          break;
        }
        default: break;
      }
    }
    return;
  }
  if (id == 0x080) {  // SYNC: every operational node answers with its TPDOs
    for (Node& n : nodes_) {
      if (n.nmt != 0x05) continue;
      std::uint8_t t1[6];
      const std::uint16_t sw = statusword_of(n);
      const auto pos = static_cast<std::int32_t>(n.position);
      std::memcpy(t1, &sw, 2);
      std::memcpy(t1 + 2, &pos, 4);
      send(0x180u + n.id, t1, 6);
      send(0x280u + n.id, reinterpret_cast<const std::uint8_t*>(&n.velocity), 4);
    }
    return;
  }
  const std::uint8_t node_id = static_cast<std::uint8_t>(id & 0x7F);
  Node* n = node(node_id);
  if (!n) return;
  const std::uint32_t fn = id & 0x780;
  if (fn == 0x600 && dlc == 8) {
    on_sdo(*n, d);
  } else if (fn == 0x200 && dlc >= 6 && n->nmt == 0x05) {  // RPDO1
    std::uint16_t cw;
    std::int32_t tv;
    std::memcpy(&cw, d, 2);
    std::memcpy(&tv, d + 2, 4);
    on_controlword(*n, cw);
    n->target_velocity = tv;
  }
}

void Cia402DriveTwin::step(hal::timestamp_ns now) {
  can_frame f{};
  for (;;) {
    const ssize_t r = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
    if (r != static_cast<ssize_t>(sizeof f)) break;
    on_frame(f.can_id & CAN_SFF_MASK, f.data, f.can_dlc, now);
  }
  const double dt = last_ < 0 ? 0.0 : hal::to_seconds(now - last_);
  last_ = now;
  for (Node& n : nodes_) {
    // The motor follows the target at once when enabled and stops otherwise (the base physics
    // lives in the simulator; this twin speaks the protocol).
    n.velocity = n.power == Power::OperationEnabled ? n.target_velocity : 0;
    n.position += n.velocity * dt;
    if (!n.silent && n.heartbeat_ms > 0 && now >= n.next_heartbeat) {
      send(0x700u + n.id, &n.nmt, 1);
      n.next_heartbeat = now + static_cast<hal::timestamp_ns>(n.heartbeat_ms) * hal::kNsPerMs;
    }
  }
}

void Cia402DriveTwin::inject_fault(std::uint8_t id, std::uint16_t code) {
  Node* n = node(id);
  if (!n) return;
  n->power = Power::Fault;
  std::uint8_t e[8] = {static_cast<std::uint8_t>(code & 0xFF), static_cast<std::uint8_t>(code >> 8), 0x01, 0, 0, 0, 0, 0};
  send(0x080u + id, e, 8);
}

void Cia402DriveTwin::silence_heartbeat(std::uint8_t id, bool silent) {
  if (Node* n = node(id)) n->silent = silent;
}

std::uint16_t Cia402DriveTwin::statusword(std::uint8_t id) const { return node(id) ? statusword_of(*node(id)) : 0; }
std::int32_t Cia402DriveTwin::target_velocity(std::uint8_t id) const { return node(id) ? node(id)->target_velocity : 0; }
std::int32_t Cia402DriveTwin::position(std::uint8_t id) const { return node(id) ? static_cast<std::int32_t>(node(id)->position) : 0; }
std::uint8_t Cia402DriveTwin::nmt_state(std::uint8_t id) const { return node(id) ? node(id)->nmt : 0; }

}  // namespace robot::sim
