// The drive twin's bus side: frames in and out (29-bit, RTR and error frames are not for it),
// NMT with its state rules, boot-up and heartbeat, EMCY, the supervision of its master, and the
// test hooks. The object dictionary, SDO server, PDOs and power state machine have files of
// their own (drive_twin_*.cpp).
#include "hal_sim/twins/cia402_drive_twin.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace robot::sim {

namespace {
namespace nmt = drive_twin::nmt;
using drive_twin::Power;
}  // namespace

Cia402DriveTwin::Cia402DriveTwin(int bus_fd, std::vector<std::uint8_t> nodes) : fd_(bus_fd) {
  for (std::uint8_t id : nodes) {
    Node n;
    n.id = id;
    n.identity = {kTwinVendorId, kTwinProductCode, 0x00010000, 0x1000u + id};
    nodes_.push_back(n);
  }
  for (Node& n : nodes_) boot(n, true);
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

void Cia402DriveTwin::boot(Node& n, bool application_too) {
  // Reset node (and a power cycle) restores every object, reset communication the communication
  // objects only; both end in pre-operational with a boot-up message.
  if (application_too) reset_application_objects(n);
  reset_communication_objects(n);
  n.nmt = nmt::kPreOperational;
  n.pending_nmt = 0;
  n.state_changed = false;
  n.next_heartbeat = 0;  // the first heartbeat with the next step
  const std::uint8_t boot_up = nmt::kBootUp;
  send(0x700u + n.id, &boot_up, 1);
}

void Cia402DriveTwin::on_nmt(Node& n, std::uint8_t command, hal::timestamp_ns now) {
  if (n.nmt_delay_ms == 0) return apply_nmt(n, command, now);
  n.pending_nmt = command;
  n.pending_nmt_at = now + static_cast<hal::timestamp_ns>(n.nmt_delay_ms) * hal::kNsPerMs;
}

void Cia402DriveTwin::apply_nmt(Node& n, std::uint8_t command, hal::timestamp_ns) {
  const std::uint8_t before = n.nmt;
  // CiA 402: entering Stopped or a reset while enabled counts as a lost connection (0x6007).
  const bool enabled = n.power == Power::OperationEnabled;
  switch (command) {
    case 0x01:
      n.nmt = nmt::kOperational;
      if (before != nmt::kOperational) {
        for (Pdo& t : n.tpdo) {
          t.syncs = 0;
          t.sent_once = false;  // event-driven TPDOs go out once on entering operational
        }
        for (Pdo& r : n.rpdo) r.last_rx = -1;
      }
      break;
    case 0x02:
      if (enabled) abort_connection(n, 0x8100);
      n.nmt = nmt::kStopped;
      break;
    case 0x80: n.nmt = nmt::kPreOperational; break;
    case 0x81:
      boot(n, true);
      return;
    case 0x82:
      if (enabled) abort_connection(n, 0x8100);
      boot(n, false);
      return;
    default: return;  // not an NMT command: ignored
  }
  if (n.nmt != before) n.state_changed = true;
  if (before == nmt::kStopped && n.nmt != nmt::kStopped && n.emcy_pending) {
    n.emcy_pending = false;
    send(0x080u + n.id, n.pending_emcy, 8);
  }
}

void Cia402DriveTwin::on_frame(std::uint32_t id, const std::uint8_t* d, std::uint8_t dlc, hal::timestamp_ns now) {
  if (id == 0x000) {  // NMT: exactly two bytes, command and node (0: all)
    if (dlc != 2) return;
    for (Node& n : nodes_)
      if (n.powered && (d[1] == 0 || d[1] == n.id)) on_nmt(n, d[0], now);
    return;
  }
  if (id == 0x080) {  // SYNC
    for (Node& n : nodes_)
      if (n.powered && n.nmt == nmt::kOperational) on_sync(n, now);
    return;
  }
  for (Node& n : nodes_)
    if (n.powered && n.consumer_ms != 0 && id == 0x700u + n.consumer_node) n.last_master_heartbeat = now;
  for (Node& n : nodes_) {
    if (!n.powered || n.nmt != nmt::kOperational) continue;
    for (Pdo& r : n.rpdo)
      if (r.valid() && id == (r.cob_id & 0x7FFu)) on_rpdo(n, r, d, dlc, now);
  }
  if ((id & 0x780) == 0x600) {
    Node* n = node(static_cast<std::uint8_t>(id & 0x7F));
    if (n && n->powered) on_sdo(*n, d, dlc, now);
  }
}

void Cia402DriveTwin::step(hal::timestamp_ns now) {
  can_frame f{};
  for (;;) {
    const ssize_t r = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
    if (r != static_cast<ssize_t>(sizeof f)) break;
    if (bus_off_) continue;  // a bus-off controller neither sends nor receives
    // CANopen's services use 11-bit identifiers; remote requests are served by nobody here.
    if (f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) continue;
    on_frame(f.can_id & CAN_SFF_MASK, f.data, std::min<std::uint8_t>(f.can_dlc, 8), now);
  }
  const double dt = last_ < 0 ? 0.0 : hal::to_seconds(now - last_);
  last_ = now;
  for (Node& n : nodes_) {
    if (!n.powered) {
      n.speed = 0;
      n.velocity = 0;
      continue;
    }
    if (n.pending_nmt != 0 && now >= n.pending_nmt_at) {
      const std::uint8_t c = n.pending_nmt;
      n.pending_nmt = 0;
      apply_nmt(n, c, now);
    }
    supervise_master(n, now);
    move_motor(n, dt, now);
    if (n.nmt == nmt::kOperational) send_due_tpdos(n, now);
    if (!n.silent && n.heartbeat_ms > 0 && (now >= n.next_heartbeat || n.state_changed)) {
      send(0x700u + n.id, &n.nmt, 1);
      n.next_heartbeat = now + static_cast<hal::timestamp_ns>(n.heartbeat_ms) * hal::kNsPerMs;
    }
    n.state_changed = false;
  }
}

void Cia402DriveTwin::skip_unobserved(hal::duration_ns unseen) {
  for (Node& n : nodes_) {
    if (n.last_master_heartbeat >= 0) n.last_master_heartbeat += unseen;
    for (Pdo& r : n.rpdo)
      if (r.last_rx >= 0) r.last_rx += unseen;
  }
  ++own_stalls_;
}

void Cia402DriveTwin::supervise_master(Node& n, hal::timestamp_ns now) {
  // CiA 301: heartbeat consumption starts with the first heartbeat heard; an RPDO deadline with
  // the first RPDO, and only while operational (PDOs flow only then).
  if (n.consumer_ms != 0 && n.last_master_heartbeat >= 0 && now - n.last_master_heartbeat > n.consumer_ms * hal::kNsPerMs)
    return communication_lost(n, 0x8130);  // life guard / heartbeat error
  if (n.nmt != nmt::kOperational) return;
  for (const Pdo& r : n.rpdo)
    if (r.valid() && r.event_ms != 0 && r.last_rx >= 0 && now - r.last_rx > r.event_ms * hal::kNsPerMs)
      return communication_lost(n, 0x8250);  // RPDO timeout
}

void Cia402DriveTwin::communication_lost(Node& n, std::uint16_t code) {
  n.last_master_heartbeat = -1;
  for (Pdo& r : n.rpdo) r.last_rx = -1;
  ++n.comm_losses;
  if (n.comm_loss_option == 1) {
    n.error_register |= 0x10;  // communication error
    return fault(n, code);
  }
  emcy(n, code, 0x11);  // generic + communication error
  abort_connection(n, code);
}

void Cia402DriveTwin::abort_connection(Node& n, std::uint16_t code) {
  switch (n.comm_loss_option) {  // 0x6007, abort connection option code
    case 1: fault(n, code); break;
    case 2: n.power = Power::SwitchOnDisabled; break;  // disable voltage
    case 3:  // quick stop
      if (n.power == Power::OperationEnabled) n.power = n.quick_stop_option == 0 ? Power::SwitchOnDisabled : Power::QuickStopActive;
      break;
    default: break;
  }
}

void Cia402DriveTwin::emcy(Node& n, std::uint16_t code, std::uint8_t error_register) {
  const std::uint8_t e[8] = {static_cast<std::uint8_t>(code & 0xFF), static_cast<std::uint8_t>(code >> 8), error_register, 0, 0, 0, 0, 0};
  if (n.nmt == nmt::kStopped) {  // CiA 301: no EMCY in Stopped; it goes out once the node may speak
    std::memcpy(n.pending_emcy, e, 8);
    n.emcy_pending = true;
    return;
  }
  send(0x080u + n.id, e, 8);
}

void Cia402DriveTwin::inject_fault(std::uint8_t id, std::uint16_t code, bool held) {
  Node* n = node(id);
  if (!n) return;
  n->fault_held = held;
  fault(*n, code);
}

void Cia402DriveTwin::release_fault(std::uint8_t id) {
  if (Node* n = node(id)) n->fault_held = false;
}

void Cia402DriveTwin::inject_warning(std::uint8_t id, std::uint16_t code) {
  if (Node* n = node(id)) emcy(*n, code, 0x00);
}

void Cia402DriveTwin::reboot(std::uint8_t id) {
  if (Node* n = node(id)) boot(*n, true);
}

void Cia402DriveTwin::set_powered(std::uint8_t id, bool on) {
  Node* n = node(id);
  if (!n || n->powered == on) return;
  n->powered = on;
  if (on) boot(*n, true);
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

void Cia402DriveTwin::set_identity(std::uint8_t id, std::uint32_t vendor_id, std::uint32_t product_code) {
  if (Node* n = node(id)) {
    n->identity.vendor_id = vendor_id;
    n->identity.product_code = product_code;
  }
}

void Cia402DriveTwin::set_nmt_delay(std::uint8_t id, std::uint16_t ms) {
  if (Node* n = node(id)) n->nmt_delay_ms = ms;
}

void Cia402DriveTwin::set_mode_switch(std::uint8_t id, std::uint16_t delay_ms, bool follows) {
  if (Node* n = node(id)) {
    n->mode_delay_ms = delay_ms;
    n->mode_follows = follows;
  }
}

void Cia402DriveTwin::set_tpdo_mapping(std::uint8_t id, int which, const std::vector<std::uint32_t>& entries) {
  Node* n = node(id);
  if (!n) return;
  Pdo& t = n->tpdo[which & 3];
  if (entries.empty()) t.cob_id |= drive_twin::kPdoInvalid;
  t.count = static_cast<std::uint8_t>(std::min<std::size_t>(entries.size(), 8));
  for (std::size_t i = 0; i < t.count; ++i) t.map[i] = entries[i];
}

void Cia402DriveTwin::refuse_object(std::uint8_t id, std::uint16_t index) {
  if (Node* n = node(id)) n->refused = index;
}

std::vector<std::uint32_t> Cia402DriveTwin::tpdo_mapping(std::uint8_t id, int which) const {
  const Node* n = node(id);
  if (!n) return {};
  const Pdo& t = n->tpdo[which & 3];
  return {t.map, t.map + t.count};
}

std::vector<std::uint32_t> Cia402DriveTwin::rpdo_mapping(std::uint8_t id, int which) const {
  const Node* n = node(id);
  if (!n) return {};
  const Pdo& r = n->rpdo[which & 3];
  return {r.map, r.map + r.count};
}

std::uint32_t Cia402DriveTwin::tpdo_cob_id(std::uint8_t id, int which) const { return node(id) ? node(id)->tpdo[which & 3].cob_id : 0; }
std::uint32_t Cia402DriveTwin::rpdo_cob_id(std::uint8_t id, int which) const { return node(id) ? node(id)->rpdo[which & 3].cob_id : 0; }

bool Cia402DriveTwin::enabled(std::uint8_t id) const { return node(id) && node(id)->power == Power::OperationEnabled; }

std::uint16_t Cia402DriveTwin::statusword(std::uint8_t id) const { return node(id) ? statusword_of(*node(id)) : 0; }
std::int32_t Cia402DriveTwin::target_velocity(std::uint8_t id) const { return node(id) ? node(id)->target_velocity : 0; }
std::int32_t Cia402DriveTwin::position(std::uint8_t id) const { return node(id) ? static_cast<std::int32_t>(node(id)->position) : 0; }
std::uint8_t Cia402DriveTwin::nmt_state(std::uint8_t id) const { return node(id) ? node(id)->nmt : 0; }
std::int8_t Cia402DriveTwin::mode_display(std::uint8_t id) const { return node(id) ? node(id)->mode_display : 0; }

}  // namespace robot::sim
