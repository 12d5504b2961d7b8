// The drive twin's object dictionary: what each object holds, its size, who may write it and
// which values it takes, and the factory defaults a reset restores. Shared by the SDO server and
// the PDOs (which carry the same objects).
#include <cstring>

#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::sim {

namespace drive_twin {

int mappable_bits(std::uint16_t index, bool receive) {
  switch (index) {
    case 0x6040: return receive ? 16 : 0;
    case 0x6060: return receive ? 8 : 0;
    case 0x607A: case 0x60FF: return receive ? 32 : 0;
    case 0x1001: case 0x6061: return receive ? 0 : 8;
    case 0x603F: case 0x6041: return receive ? 0 : 16;
    case 0x6064: case 0x606C: return receive ? 0 : 32;
    default: return 0;
  }
}

const char* device_name() { return "robotd CiA 402 drive twin"; }

bool writable(std::uint16_t index, std::uint8_t sub) {
  const std::uint16_t base = index & 0xFFFC;
  if (base == 0x1600 || base == 0x1A00) return true;       // mapping, count included
  if (base == 0x1400 || base == 0x1800) return sub != 0;   // communication parameters
  switch (index) {
    case 0x1016: return sub == 1;
    case 0x1017: case 0x6007: case 0x6040: case 0x605A: case 0x6060: case 0x607A: case 0x6083: case 0x6085: case 0x60FF:
      return true;
    default: return false;
  }
}

}  // namespace drive_twin

namespace {
using namespace drive_twin;
namespace ac = drive_twin::abort_code;

// Modes of operation this drive has (0x6502 bit n-1 for mode n): profile velocity (3) and cyclic
// synchronous velocity (9). Profile position, homing, torque... are refused.
constexpr std::uint32_t kSupportedModes = (1u << 2) | (1u << 8);
bool mode_supported(std::int8_t m) { return m >= 1 && m <= 10 && (kSupportedModes & (1u << (m - 1))) != 0; }

// CAN identifiers no PDO may take (CiA 301 restricted COB-IDs: NMT, SYNC/EMCY, TIME, SDO, heartbeat, LSS).
bool restricted_id(std::uint32_t id) {
  return id == 0x000 || (id >= 0x001 && id <= 0x07F) || (id >= 0x101 && id <= 0x180) || (id >= 0x581 && id <= 0x5FF) ||
         (id >= 0x601 && id <= 0x67F) || (id >= 0x6E0 && id <= 0x6FF) || id >= 0x701;
}

// Which PDO an index addresses: 0x1400-3 / 0x1600-3 receive, 0x1800-3 / 0x1A00-3 transmit.
bool pdo_index(std::uint16_t index, bool& receive, bool& mapping, int& which) {
  const std::uint16_t base = index & 0xFFFC;
  if (base != 0x1400 && base != 0x1600 && base != 0x1800 && base != 0x1A00) return false;
  receive = base == 0x1400 || base == 0x1600;
  mapping = base == 0x1600 || base == 0x1A00;
  which = index & 0x3;
  return true;
}
}  // namespace

void Cia402DriveTwin::reset_communication_objects(Node& n) {
  // What reset communication (and a power cycle) restores: the PDO sets as this drive ships them
  // (all four each way valid: a master must switch off what it does not use), heartbeat producer
  // 100 ms, no consumer.
  static constexpr std::uint32_t rx_maps[kPdos][2] = {
      {0x60400010, 0}, {0x60400010, 0x60600008}, {0x60400010, 0x607A0020}, {0x60400010, 0x60FF0020}};
  static constexpr std::uint32_t tx_maps[kPdos][2] = {
      {0x60410010, 0}, {0x60410010, 0x60610008}, {0x60410010, 0x60640020}, {0x60410010, 0x606C0020}};
  for (int i = 0; i < kPdos; ++i) {
    Pdo r, t;
    r.cob_id = 0x200u + 0x100u * i + n.id;
    r.count = rx_maps[i][1] ? 2 : 1;
    std::memcpy(r.map, rx_maps[i], sizeof rx_maps[i]);
    t.cob_id = kNoRtr | (0x180u + 0x100u * i + n.id);
    t.transmission = i < 2 ? 0xFF : 1;  // TPDO1/2 on change, TPDO3/4 on every SYNC
    t.count = tx_maps[i][1] ? 2 : 1;
    std::memcpy(t.map, tx_maps[i], sizeof tx_maps[i]);
    n.rpdo[i] = r;
    n.tpdo[i] = t;
  }
  n.heartbeat_ms = 100;
  n.consumer_node = 0;
  n.consumer_ms = 0;
  n.last_master_heartbeat = -1;
  n.seg_active = false;
}

void Cia402DriveTwin::reset_application_objects(Node& n) {
  // What reset node (and a power cycle) restores besides: no mode, factory ramps and reactions,
  // the power stage off and (an incremental encoder) position counting from zero again.
  n.power = drive_twin::Power::NotReadyToSwitchOn;
  n.controlword = 0;
  n.mode = n.mode_display = 0;
  n.mode_switch_at = -1;
  n.quick_stop_option = 2;
  n.comm_loss_option = 1;
  n.profile_accel = n.quick_stop_decel = 0;
  n.target_velocity = n.target_position = 0;
  n.fault_held = false;
  n.error_code = 0;
  n.error_register = 0;
  n.emcy_pending = false;
  n.speed = 0;
  if (!n.external) {
    n.velocity = 0;
    n.position = 0;
  }
}

std::uint32_t Cia402DriveTwin::read_object(const Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t& v,
                                           std::uint8_t& size) const {
  bool receive = false, mapping = false;
  int which = 0;
  if (pdo_index(index, receive, mapping, which)) {
    const Pdo& pdo = receive ? n.rpdo[which] : n.tpdo[which];
    size = 1;
    if (mapping) {
      if (sub == 0) { v = pdo.count; return 0; }
      if (sub > 8) return ac::kNoSubIndex;
      v = pdo.map[sub - 1];
      size = 4;
      return 0;
    }
    switch (sub) {
      case 0: v = 5; return 0;  // highest sub-index
      case 1: v = pdo.cob_id; size = 4; return 0;
      case 2: v = pdo.transmission; return 0;
      case 3: if (receive) return ac::kNoSubIndex; v = pdo.inhibit_100us; size = 2; return 0;
      case 5: v = pdo.event_ms; size = 2; return 0;
      default: return ac::kNoSubIndex;
    }
  }
  // Records with sub-indices.
  if (index == 0x1016 || index == 0x1018) {
    size = 1;
    if (sub == 0) { v = index == 0x1016 ? 1 : 4; return 0; }
    size = 4;
    if (index == 0x1016) {
      if (sub != 1) return ac::kNoSubIndex;
      v = static_cast<std::uint32_t>(n.consumer_node) << 16 | n.consumer_ms;
      return 0;
    }
    switch (sub) {
      case 1: v = n.identity.vendor_id; return 0;
      case 2: v = n.identity.product_code; return 0;
      case 3: v = n.identity.revision; return 0;
      case 4: v = n.identity.serial; return 0;
      default: return ac::kNoSubIndex;
    }
  }
  // Plain variables: sub-index 0 only.
  std::uint32_t value = 0;
  std::uint8_t bytes = 0;
  switch (index) {
    case 0x1000: value = 0x00020192; bytes = 4; break;  // CiA 402 device, servo drive
    case 0x1001: value = n.error_register; bytes = 1; break;
    case 0x1008: value = 0; bytes = static_cast<std::uint8_t>(std::strlen(device_name())); break;
    case 0x1017: value = n.heartbeat_ms; bytes = 2; break;
    case 0x6007: value = static_cast<std::uint16_t>(n.comm_loss_option); bytes = 2; break;
    case 0x603F: value = n.error_code; bytes = 2; break;
    case 0x6040: value = n.controlword; bytes = 2; break;
    case 0x6041: value = statusword_of(n); bytes = 2; break;
    case 0x605A: value = static_cast<std::uint16_t>(n.quick_stop_option); bytes = 2; break;
    case 0x6060: value = static_cast<std::uint8_t>(n.mode); bytes = 1; break;
    case 0x6061: value = static_cast<std::uint8_t>(n.mode_display); bytes = 1; break;
    case 0x6064: value = static_cast<std::uint32_t>(static_cast<std::int32_t>(n.position)); bytes = 4; break;
    case 0x606C: value = static_cast<std::uint32_t>(n.velocity); bytes = 4; break;
    case 0x607A: value = static_cast<std::uint32_t>(n.target_position); bytes = 4; break;
    case 0x6083: value = n.profile_accel; bytes = 4; break;
    case 0x6085: value = n.quick_stop_decel; bytes = 4; break;
    case 0x60FF: value = static_cast<std::uint32_t>(n.target_velocity); bytes = 4; break;
    case 0x6502: value = kSupportedModes; bytes = 4; break;
    default: return ac::kNoObject;
  }
  if (sub != 0) return ac::kNoSubIndex;
  v = value;
  size = bytes;
  return 0;
}

std::uint32_t Cia402DriveTwin::write_pdo_parameter(Pdo& pdo, bool mapping, bool receive, std::uint8_t sub, std::uint32_t v) {
  if (!mapping) {
    switch (sub) {
      case 1: {
        const std::uint32_t id = v & 0x7FFu;
        const bool valid = (v & kPdoInvalid) == 0;
        // Bits 11-29 zero (this drive has no 29-bit PDOs); a valid PDO keeps its identifier; a
        // PDO becomes valid only with a mapping and an identifier no other service uses; a TPDO
        // must say "no RTR" (bit 30): this drive answers no remote requests.
        if ((v & 0x3FFFF800u) != 0 || (valid && pdo.valid() && id != (pdo.cob_id & 0x7FFu)) ||
            (valid && (pdo.count == 0 || restricted_id(id))) || (!receive && (v & kNoRtr) == 0))
          return abort_code::kValueRange;
        pdo.cob_id = v;
        pdo.syncs = 0;
        pdo.sent_once = false;
        pdo.last_rx = -1;
        pdo.rx_pending = false;
        return 0;
      }
      case 2:
        // 0-240 synchronous, 254/255 event-driven; 252/253 need RTR, 241-251 are reserved.
        if (v > 0xFF || (v > 240 && v < 254)) return abort_code::kValueRange;
        pdo.transmission = static_cast<std::uint8_t>(v);
        pdo.syncs = 0;
        return 0;
      case 3:
        if (receive) return abort_code::kNoSubIndex;
        if (pdo.valid()) return abort_code::kValueRange;  // CiA 301: not while the PDO exists
        pdo.inhibit_100us = static_cast<std::uint16_t>(v);
        return 0;
      case 5:
        pdo.event_ms = static_cast<std::uint16_t>(v);
        pdo.last_rx = -1;
        return 0;
      case 0: return abort_code::kReadOnly;
      default: return abort_code::kNoSubIndex;
    }
  }
  if (pdo.valid()) return abort_code::kDeviceState;  // CiA 301: invalidate the PDO before touching its mapping
  if (sub == 0) {
    if (v > 8) return abort_code::kPdoTooLong;
    int bits = 0;
    for (std::uint32_t i = 0; i < v; ++i) bits += static_cast<int>(pdo.map[i] & 0xFF);
    if (bits > 64) return abort_code::kPdoTooLong;
    pdo.count = static_cast<std::uint8_t>(v);
    return 0;
  }
  if (sub > 8) return abort_code::kNoSubIndex;
  if (pdo.count != 0) return abort_code::kDeviceState;  // the count must be 0 while entries change
  const auto index = static_cast<std::uint16_t>(v >> 16);
  const int bits = mappable_bits(index, receive);
  if (bits == 0 || ((v >> 8) & 0xFF) != 0 || static_cast<int>(v & 0xFF) != bits) return abort_code::kNotMappable;
  pdo.map[sub - 1] = v;
  return 0;
}

std::uint32_t Cia402DriveTwin::write_object(Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t v, hal::timestamp_ns now) {
  if (n.refused != 0 && index == n.refused) return abort_code::kValueRange;
  bool receive = false, mapping = false;
  int which = 0;
  if (pdo_index(index, receive, mapping, which)) return write_pdo_parameter(receive ? n.rpdo[which] : n.tpdo[which], mapping, receive, sub, v);
  switch (index) {
    case 0x1016:
      if (sub == 0) return abort_code::kReadOnly;
      if (sub != 1) return abort_code::kNoSubIndex;
      if ((v >> 24) != 0) return abort_code::kValueRange;
      n.consumer_node = static_cast<std::uint8_t>(v >> 16);
      n.consumer_ms = static_cast<std::uint16_t>(v & 0xFFFF);
      n.last_master_heartbeat = -1;
      return 0;
    case 0x1017: n.heartbeat_ms = static_cast<std::uint16_t>(v); return 0;
    case 0x6007: {
      const auto o = static_cast<std::int16_t>(v);
      if (o < 0 || o > 3) return abort_code::kValueRange;
      n.comm_loss_option = o;
      return 0;
    }
    case 0x605A: {
      // Supported: 0 coast, 1 slow-down ramp, 2 quick-stop ramp (both then switch on disabled),
      // 5 / 6 the same ramps staying in quick stop active. Current and voltage limits are not.
      const auto o = static_cast<std::int16_t>(v);
      if (o != 0 && o != 1 && o != 2 && o != 5 && o != 6) return abort_code::kValueRange;
      n.quick_stop_option = o;
      return 0;
    }
    case 0x6040: on_controlword(n, static_cast<std::uint16_t>(v)); return 0;
    case 0x6060: {
      const auto m = static_cast<std::int8_t>(v);
      if (!mode_supported(m)) return abort_code::kValueRange;
      n.mode = m;
      // The drive takes the new mode at once, later, or (a drive that will not switch in its
      // present state) never: what the master must read back in 0x6061.
      n.mode_switch_at = n.mode_follows ? now + static_cast<hal::timestamp_ns>(n.mode_delay_ms) * hal::kNsPerMs : -1;
      if (n.mode_follows && n.mode_delay_ms == 0) n.mode_display = m;
      return 0;
    }
    case 0x6083: n.profile_accel = v; return 0;
    case 0x6085: n.quick_stop_decel = v; return 0;
    case 0x607A: n.target_position = static_cast<std::int32_t>(v); return 0;
    case 0x60FF: n.target_velocity = static_cast<std::int32_t>(v); return 0;
    default: break;
  }
  std::uint32_t dummy = 0;
  std::uint8_t size = 0;
  const std::uint32_t err = read_object(n, index, sub, dummy, size);
  return err != 0 ? err : abort_code::kReadOnly;  // it exists, and nobody may write it
}

}  // namespace robot::sim
