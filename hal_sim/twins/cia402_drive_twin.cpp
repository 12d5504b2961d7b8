#include "hal_sim/twins/cia402_drive_twin.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace robot::sim {

Cia402DriveTwin::Cia402DriveTwin(int bus_fd, std::vector<std::uint8_t> nodes) : fd_(bus_fd) {
  for (std::uint8_t id : nodes) {
    Node n;
    n.id = id;
    reset_objects(n);
    nodes_.push_back(n);
  }
  for (const Node& n : nodes_) {
    const std::uint8_t boot = 0x00;  // boot-up message
    send(0x700u + n.id, &boot, 1);
  }
}

void Cia402DriveTwin::reset_objects(Node& n) {
  // What a power cycle leaves: factory defaults, pre-operational, power stage off, and (an
  // incremental encoder) position counting from zero again.
  Node fresh;
  fresh.id = n.id;
  fresh.external = n.external;
  if (n.external) fresh.position = n.position;
  // CiA 402 default mapping, which the master may rewrite.
  fresh.rpdo.cob_id = 0x200u + n.id;
  fresh.rpdo.count = 2;
  fresh.rpdo.map[0] = 0x60400010;
  fresh.rpdo.map[1] = 0x60FF0020;
  fresh.tpdo[0].cob_id = 0x180u + n.id;
  fresh.tpdo[0].transmission = 1;
  fresh.tpdo[0].count = 2;
  fresh.tpdo[0].map[0] = 0x60410010;
  fresh.tpdo[0].map[1] = 0x60640020;
  fresh.tpdo[1].cob_id = 0x280u + n.id;
  fresh.tpdo[1].transmission = 1;
  fresh.tpdo[1].count = 1;
  fresh.tpdo[1].map[0] = 0x606C0020;
  fresh.comm_losses = n.comm_losses;
  fresh.silent = n.silent;    // test hooks outlive a reboot
  fresh.refused = n.refused;
  n = fresh;
}

Cia402DriveTwin::~Cia402DriveTwin() {
  if (fd_ >= 0) ::close(fd_);
}

void Cia402DriveTwin::attach(int bus_fd) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = bus_fd;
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
  if (bus_off_) return;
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
    // Fault reset on the rising edge, refused while the cause persists.
    if ((cw & 0x80) && !(prev & 0x80) && !n.fault_held) n.power = Power::SwitchOnDisabled;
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

namespace {
constexpr std::uint32_t kAbortUnsupported = 0x06010000, kAbortReadOnly = 0x06010002, kAbortNoObject = 0x06020000,
                        kAbortNotMappable = 0x06040041, kAbortPdoTooLong = 0x06040042, kAbortSubIndex = 0x06090011,
                        kAbortDeviceState = 0x08000022, kAbortCommand = 0x05040001,
                        kAbortValueRange = 0x06090030;
// Objects a PDO may carry, with their size in bits.
int mappable_bits(std::uint16_t index) {
  switch (index) {
    case 0x6040: case 0x6041: return 16;
    case 0x60FF: case 0x6064: case 0x606C: return 32;
    default: return 0;
  }
}
}  // namespace

std::uint32_t Cia402DriveTwin::read_object(const Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t& v,
                                           std::uint8_t& size) const {
  size = 4;
  const bool tx = index == 0x1800 || index == 0x1801 || index == 0x1A00 || index == 0x1A01;
  if (index == 0x1400 || index == 0x1600 || tx) {
    const Pdo& pdo = index == 0x1400 || index == 0x1600 ? n.rpdo : n.tpdo[index & 1];
    if ((index & 0x0200) != 0) {  // mapping 0x16xx / 0x1Axx
      if (sub == 0) { v = pdo.count; size = 1; return 0; }
      if (sub > 8) return kAbortSubIndex;
      v = pdo.map[sub - 1];
      return 0;
    }
    if (sub == 0) { v = 5; size = 1; return 0; }
    if (sub == 1) { v = pdo.cob_id; return 0; }
    if (sub == 2) { v = pdo.transmission; size = 1; return 0; }
    if (sub == 5 && !tx) { v = n.rpdo_deadline_ms; size = 2; return 0; }
    return kAbortSubIndex;
  }
  switch (index) {
    case 0x1000: v = 0x00020192; return 0;
    case 0x1016:
      if (sub == 0) { v = 1; size = 1; return 0; }
      if (sub != 1) return kAbortSubIndex;
      v = static_cast<std::uint32_t>(n.consumer_node) << 16 | n.consumer_ms;
      return 0;
    case 0x6007: v = static_cast<std::uint16_t>(n.comm_loss_option); size = 2; return 0;
    case 0x6083: v = n.profile_accel; return 0;
    case 0x6085: v = n.quick_stop_decel; return 0;
    case 0x1017: v = n.heartbeat_ms; size = 2; return 0;
    case 0x6040: v = n.controlword; size = 2; return 0;
    case 0x6041: v = statusword_of(n); size = 2; return 0;
    case 0x6060: case 0x6061: v = static_cast<std::uint8_t>(n.mode); size = 1; return 0;
    case 0x6064: v = static_cast<std::uint32_t>(static_cast<std::int32_t>(n.position)); return 0;
    case 0x606C: v = static_cast<std::uint32_t>(n.velocity); return 0;
    case 0x60FF: v = static_cast<std::uint32_t>(n.target_velocity); return 0;
    default: return kAbortNoObject;
  }
}

std::uint32_t Cia402DriveTwin::write_pdo_parameter(Pdo& pdo, bool mapping, bool receive, std::uint8_t sub, std::uint32_t v) {
  const bool valid = (pdo.cob_id & 0x80000000u) == 0;
  if (!mapping) {
    if (sub == 1) {
      // Only the valid bit and the 11-bit identifier; a valid PDO's identifier cannot change.
      if (valid && (v & 0x80000000u) == 0 && (v & 0x7FFu) != (pdo.cob_id & 0x7FFu)) return kAbortDeviceState;
      pdo.cob_id = v & 0x800007FFu;
      return 0;
    }
    if (sub == 2) {
      if (!receive && v != 0xFF && (v == 0 || v > 240)) return kAbortUnsupported;  // the twin sends on SYNC
      pdo.transmission = static_cast<std::uint8_t>(v);
      return 0;
    }
    return sub == 0 ? kAbortReadOnly : kAbortSubIndex;
  }
  if (valid) return kAbortDeviceState;  // CiA 301: invalidate the PDO before touching its mapping
  if (sub == 0) {
    if (v > 8) return kAbortPdoTooLong;
    int bits = 0;
    for (std::uint32_t i = 0; i < v; ++i) bits += static_cast<int>(pdo.map[i] & 0xFF);
    if (bits > 64) return kAbortPdoTooLong;
    pdo.count = static_cast<std::uint8_t>(v);
    return 0;
  }
  if (sub > 8) return kAbortSubIndex;
  if (pdo.count != 0) return kAbortDeviceState;  // the count must be 0 while entries change
  const auto index = static_cast<std::uint16_t>(v >> 16);
  const int bits = mappable_bits(index);
  const bool direction_ok = receive ? (index == 0x6040 || index == 0x60FF) : (index != 0x6040 && index != 0x60FF);
  if (bits == 0 || !direction_ok || ((v >> 8) & 0xFF) != 0 || static_cast<int>(v & 0xFF) != bits) return kAbortNotMappable;
  pdo.map[sub - 1] = v;
  return 0;
}

std::uint32_t Cia402DriveTwin::write_object(Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t v) {
  if (n.refused != 0 && index == n.refused) return 0x06090030;  // value range of parameter exceeded
  switch (index) {
    case 0x1400:
      if (sub == 5) {  // event timer of an RPDO: its reception deadline, ms (0: off)
        if (v > 0xFFFF) return kAbortValueRange;
        n.rpdo_deadline_ms = static_cast<std::uint16_t>(v);
        n.last_rpdo = -1;
        return 0;
      }
      return write_pdo_parameter(n.rpdo, false, true, sub, v);
    case 0x1016:
      if (sub == 0) return kAbortReadOnly;
      if (sub != 1) return kAbortSubIndex;
      if ((v >> 24) != 0) return kAbortValueRange;
      n.consumer_node = static_cast<std::uint8_t>(v >> 16);
      n.consumer_ms = static_cast<std::uint16_t>(v & 0xFFFF);
      n.last_master_heartbeat = -1;
      return 0;
    case 0x6007:
      if (static_cast<std::int16_t>(v) < 0 || static_cast<std::int16_t>(v) > 3) return kAbortValueRange;
      n.comm_loss_option = static_cast<std::int16_t>(v);
      return 0;
    case 0x6083: n.profile_accel = v; return 0;
    case 0x6085: n.quick_stop_decel = v; return 0;
    case 0x1600: return write_pdo_parameter(n.rpdo, true, true, sub, v);
    case 0x1800: case 0x1801: return write_pdo_parameter(n.tpdo[index & 1], false, false, sub, v);
    case 0x1A00: case 0x1A01: return write_pdo_parameter(n.tpdo[index & 1], true, false, sub, v);
    case 0x1017: n.heartbeat_ms = static_cast<std::uint16_t>(v); return 0;
    case 0x6040: on_controlword(n, static_cast<std::uint16_t>(v)); return 0;
    case 0x6060: n.mode = static_cast<std::int8_t>(v); return 0;
    case 0x60FF: n.target_velocity = static_cast<std::int32_t>(v); return 0;
    case 0x1000: case 0x6041: case 0x6061: case 0x6064: case 0x606C: return kAbortReadOnly;
    default: return kAbortNoObject;
  }
}

void Cia402DriveTwin::on_sdo(Node& n, const std::uint8_t* d) {
  const std::uint16_t index = static_cast<std::uint16_t>(d[1] | (d[2] << 8));
  const std::uint8_t sub = d[3];
  std::uint8_t r[8] = {0, d[1], d[2], d[3], 0, 0, 0, 0};
  auto reply = [&](std::uint32_t abort_code) {
    if (abort_code != 0) {
      r[0] = 0x80;
      std::memcpy(r + 4, &abort_code, 4);
    }
    send(0x580u + n.id, r, 8);
  };
  std::uint32_t value = 0;
  std::memcpy(&value, d + 4, 4);
  const std::uint8_t cmd = d[0];
  if ((cmd & 0xE0) == 0x20) {  // download (write)
    if (!(cmd & 0x02)) return reply(kAbortCommand);  // only expedited
    if (cmd & 0x01) value &= 0xFFFFFFFFu >> (8 * ((cmd >> 2) & 0x03));  // size indicated: unused bytes ignored
    r[0] = 0x60;
    return reply(write_object(n, index, sub, value));
  }
  if ((cmd & 0xE0) == 0x40) {  // upload (read)
    std::uint32_t v = 0;
    std::uint8_t size = 4;
    const std::uint32_t err = read_object(n, index, sub, v, size);
    if (err != 0) return reply(err);
    r[0] = static_cast<std::uint8_t>(0x43 | ((4 - size) << 2));
    std::memcpy(r + 4, &v, 4);
    return reply(0);
  }
  reply(kAbortCommand);
}

void Cia402DriveTwin::send_tpdo(const Node& n, const Pdo& pdo) {
  if (pdo.cob_id & 0x80000000u) return;
  std::uint8_t data[8] = {};
  std::uint8_t at = 0;
  for (std::uint8_t i = 0; i < pdo.count; ++i) {
    std::uint32_t v = 0;
    std::uint8_t size = 0;
    read_object(n, static_cast<std::uint16_t>(pdo.map[i] >> 16), 0, v, size);
    const std::uint8_t bytes = static_cast<std::uint8_t>((pdo.map[i] & 0xFF) / 8);
    std::memcpy(data + at, &v, bytes);  // little endian, as CANopen sends
    at = static_cast<std::uint8_t>(at + bytes);
  }
  send(pdo.cob_id & 0x7FFu, data, at);
}

void Cia402DriveTwin::on_rpdo(Node& n, const std::uint8_t* d, std::uint8_t dlc) {
  std::uint8_t at = 0;
  for (std::uint8_t i = 0; i < n.rpdo.count; ++i) {
    const std::uint8_t bytes = static_cast<std::uint8_t>((n.rpdo.map[i] & 0xFF) / 8);
    if (at + bytes > dlc) return;  // shorter than the mapping: CiA 301 says ignore it
    std::uint32_t v = 0;
    std::memcpy(&v, d + at, bytes);
    if (bytes == 2) v = static_cast<std::uint32_t>(static_cast<std::int32_t>(static_cast<std::int16_t>(v)));
    write_object(n, static_cast<std::uint16_t>(n.rpdo.map[i] >> 16), 0, v);
    at = static_cast<std::uint8_t>(at + bytes);
  }
}

void Cia402DriveTwin::on_frame(std::uint32_t id, const std::uint8_t* d, std::uint8_t dlc, hal::timestamp_ns now) {
  if (id == 0x000 && dlc >= 2) {  // NMT
    for (Node& n : nodes_) {
      if (!n.powered || (d[1] != 0 && d[1] != n.id)) continue;
      switch (d[0]) {
        case 0x01: n.nmt = 0x05; break;
        case 0x02: n.nmt = 0x04; break;
        case 0x80: n.nmt = 0x7F; break;
        case 0x81:
        case 0x82: {
          reset_objects(n);
          const std::uint8_t boot = 0x00;
          send(0x700u + n.id, &boot, 1);
          break;
        }
        default: break;
      }
    }
    return;
  }
  if (id == 0x080) {  // SYNC: every operational node answers with its synchronous TPDOs
    for (Node& n : nodes_) {
      if (!n.powered || n.nmt != 0x05) continue;
      for (const Pdo& t : n.tpdo)
        if (t.transmission >= 1 && t.transmission <= 240) send_tpdo(n, t);
    }
    return;
  }
  bool heard = false;
  for (Node& n : nodes_) {
    if (n.powered && n.consumer_ms != 0 && id == 0x700u + n.consumer_node) {
      n.last_master_heartbeat = now;
      heard = true;
    }
  }
  if (heard) return;
  for (Node& n : nodes_) {
    if (n.powered && n.nmt == 0x05 && (n.rpdo.cob_id & 0x80000000u) == 0 && id == (n.rpdo.cob_id & 0x7FFu)) {
      n.last_rpdo = now;
      on_rpdo(n, d, dlc);
      return;
    }
  }
  const std::uint8_t node_id = static_cast<std::uint8_t>(id & 0x7F);
  Node* n = node(node_id);
  if (!n || !n->powered) return;
  const std::uint32_t fn = id & 0x780;
  if (fn == 0x600 && dlc == 8) {
    on_sdo(*n, d);
  }
}

void Cia402DriveTwin::step(hal::timestamp_ns now) {
  can_frame f{};
  for (;;) {
    const ssize_t r = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
    if (r != static_cast<ssize_t>(sizeof f)) break;
    if (bus_off_) continue;  // a bus-off controller neither sends nor receives
    on_frame(f.can_id & CAN_SFF_MASK, f.data, f.can_dlc, now);
  }
  const double dt = last_ < 0 ? 0.0 : hal::to_seconds(now - last_);
  last_ = now;
  for (Node& n : nodes_) {
    if (!n.powered) {
      n.speed = 0;
      n.velocity = 0;
      continue;
    }
    supervise_master(n, now);
    move_motor(n, dt);
    if (!n.silent && n.heartbeat_ms > 0 && now >= n.next_heartbeat) {
      send(0x700u + n.id, &n.nmt, 1);
      n.next_heartbeat = now + static_cast<hal::timestamp_ns>(n.heartbeat_ms) * hal::kNsPerMs;
    }
  }
}

void Cia402DriveTwin::supervise_master(Node& n, hal::timestamp_ns now) {
  // CiA 301: heartbeat consumption starts with the first heartbeat heard; the RPDO deadline with
  // the first RPDO, and only while operational (PDOs flow only then).
  std::uint16_t code = 0;
  if (n.consumer_ms != 0 && n.last_master_heartbeat >= 0 && now - n.last_master_heartbeat > n.consumer_ms * hal::kNsPerMs) {
    code = 0x8130;  // life guard / heartbeat error
  } else if (n.nmt == 0x05 && n.rpdo_deadline_ms != 0 && n.last_rpdo >= 0 && now - n.last_rpdo > n.rpdo_deadline_ms * hal::kNsPerMs) {
    code = 0x8250;  // RPDO timeout
  }
  if (code == 0) return;
  n.last_master_heartbeat = -1;
  n.last_rpdo = -1;
  ++n.comm_losses;
  emcy(n, code, 0x11);  // generic + communication error
  switch (n.comm_loss_option) {  // 0x6007, abort connection option code
    case 1: n.power = Power::Fault; break;
    case 2: n.power = Power::SwitchOnDisabled; break;
    case 3: if (n.power == Power::OperationEnabled) n.power = Power::QuickStop; break;
    default: break;
  }
}

void Cia402DriveTwin::move_motor(Node& n, double dt) {
  // Enabled: towards the target at the profile acceleration. Otherwise down to standstill at the
  // quick-stop deceleration (a drive with its power stage off brakes too; this twin does not coast).
  const double target = n.power == Power::OperationEnabled ? n.target_velocity : 0.0;
  const double rate = n.power == Power::OperationEnabled ? n.profile_accel : n.quick_stop_decel;
  if (rate <= 0 || dt <= 0) {
    n.speed = target;
  } else {
    const double step = rate * dt;
    n.speed = std::clamp(target, n.speed - step, n.speed + step);
  }
  if (n.external) return;  // the simulated base reports position and velocity (set_actual)
  n.velocity = static_cast<std::int32_t>(std::lround(n.speed));
  n.position += n.speed * dt;
}

void Cia402DriveTwin::emcy(const Node& n, std::uint16_t code, std::uint8_t error_register) {
  std::uint8_t e[8] = {static_cast<std::uint8_t>(code & 0xFF), static_cast<std::uint8_t>(code >> 8), error_register, 0, 0, 0, 0, 0};
  send(0x080u + n.id, e, 8);
}

void Cia402DriveTwin::inject_fault(std::uint8_t id, std::uint16_t code, bool held) {
  Node* n = node(id);
  if (!n) return;
  n->power = Power::Fault;
  n->fault_held = held;
  emcy(*n, code, 0x01);
}

void Cia402DriveTwin::release_fault(std::uint8_t id) {
  if (Node* n = node(id)) n->fault_held = false;
}

void Cia402DriveTwin::inject_warning(std::uint8_t id, std::uint16_t code) {
  if (const Node* n = node(id)) emcy(*n, code, 0x00);
}

void Cia402DriveTwin::reboot(std::uint8_t id) {
  Node* n = node(id);
  if (!n) return;
  reset_objects(*n);
  const std::uint8_t boot = 0x00;
  send(0x700u + id, &boot, 1);
}

void Cia402DriveTwin::set_powered(std::uint8_t id, bool on) {
  Node* n = node(id);
  if (!n || n->powered == on) return;
  n->powered = on;
  if (on) reboot(id);
}

int Cia402DriveTwin::communication_losses(std::uint8_t id) const { return node(id) ? node(id)->comm_losses : 0; }
double Cia402DriveTwin::motor_speed(std::uint8_t id) const { return node(id) ? node(id)->speed : 0.0; }
std::int32_t Cia402DriveTwin::velocity(std::uint8_t id) const { return node(id) ? node(id)->velocity : 0; }

void Cia402DriveTwin::silence_heartbeat(std::uint8_t id, bool silent) {
  if (Node* n = node(id)) n->silent = silent;
}

void Cia402DriveTwin::inject_bus_off() {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  f.can_dlc = CAN_ERR_DLC;
  ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
  bus_off_ = true;
}

void Cia402DriveTwin::bus_restart() {
  bus_off_ = false;
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  f.can_dlc = CAN_ERR_DLC;
  ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
}

void Cia402DriveTwin::set_actual(std::uint8_t id, double position_counts, std::int32_t velocity_counts_per_s) {
  if (Node* n = node(id)) {
    n->external = true;
    n->position = position_counts;
    n->velocity = velocity_counts_per_s;
  }
}

void Cia402DriveTwin::set_tpdo_mapping(std::uint8_t id, int which, const std::vector<std::uint32_t>& entries) {
  Node* n = node(id);
  if (!n) return;
  Pdo& t = n->tpdo[which & 1];
  if (entries.empty()) t.cob_id |= 0x80000000u;
  t.count = static_cast<std::uint8_t>(std::min<std::size_t>(entries.size(), 8));
  for (std::size_t i = 0; i < t.count; ++i) t.map[i] = entries[i];
}

void Cia402DriveTwin::refuse_object(std::uint8_t id, std::uint16_t index) {
  if (Node* n = node(id)) n->refused = index;
}

std::vector<std::uint32_t> Cia402DriveTwin::tpdo_mapping(std::uint8_t id, int which) const {
  const Node* n = node(id);
  if (!n) return {};
  const Pdo& t = n->tpdo[which & 1];
  return {t.map, t.map + t.count};
}

std::vector<std::uint32_t> Cia402DriveTwin::rpdo_mapping(std::uint8_t id) const {
  const Node* n = node(id);
  if (!n) return {};
  return {n->rpdo.map, n->rpdo.map + n->rpdo.count};
}

bool Cia402DriveTwin::enabled(std::uint8_t id) const { return node(id) && node(id)->power == Power::OperationEnabled; }

std::uint16_t Cia402DriveTwin::statusword(std::uint8_t id) const { return node(id) ? statusword_of(*node(id)) : 0; }
std::int32_t Cia402DriveTwin::target_velocity(std::uint8_t id) const { return node(id) ? node(id)->target_velocity : 0; }
std::int32_t Cia402DriveTwin::position(std::uint8_t id) const { return node(id) ? static_cast<std::int32_t>(node(id)->position) : 0; }
std::uint8_t Cia402DriveTwin::nmt_state(std::uint8_t id) const { return node(id) ? node(id)->nmt : 0; }

}  // namespace robot::sim
