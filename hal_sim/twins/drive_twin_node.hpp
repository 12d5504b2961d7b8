#pragma once
// The state of one simulated CiA 402 drive node, shared by the twin's parts (object dictionary,
// SDO server, PDOs, power state machine, NMT). Internal to hal_sim/twins.
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::sim::drive_twin {

// CiA 301 SDO abort codes the twin gives (the ones CANopenNode and lely give for the same cases).
namespace abort_code {
constexpr std::uint32_t kToggle = 0x05030000, kCommand = 0x05040001, kUnsupported = 0x06010000,
                        kReadOnly = 0x06010002, kNoObject = 0x06020000, kNotMappable = 0x06040041,
                        kPdoTooLong = 0x06040042, kLengthTooHigh = 0x06070012, kLengthTooLow = 0x06070013,
                        kNoSubIndex = 0x06090011, kValueRange = 0x06090030, kDeviceState = 0x08000022;
}

namespace nmt {
constexpr std::uint8_t kBootUp = 0x00, kStopped = 0x04, kOperational = 0x05, kPreOperational = 0x7F;
}

enum class Power : std::uint8_t {
  NotReadyToSwitchOn, SwitchOnDisabled, ReadyToSwitchOn, SwitchedOn, OperationEnabled, QuickStopActive,
  FaultReactionActive, Fault
};

constexpr int kPdos = 4;  // RPDO1..4 and TPDO1..4, as typical drives have
constexpr std::uint32_t kPdoInvalid = 0x80000000u, kNoRtr = 0x40000000u;

struct Pdo {
  std::uint32_t cob_id = kPdoInvalid;  // bit 31 invalid, bit 30 no RTR (kept as written), bits 0-10 the identifier
  std::uint8_t transmission = 0xFF;
  std::uint16_t inhibit_100us = 0;  // TPDO: least time between two event-driven transmissions
  std::uint16_t event_ms = 0;       // TPDO: event timer; RPDO: reception deadline (0: off)
  std::uint8_t count = 0;
  std::uint32_t map[8] = {};  // index << 16 | sub << 8 | bits
  // Run time, not in the dictionary.
  int syncs = 0;                      // SYNCs since the last synchronous transmission
  bool due = false;                   // to send at the end of this step
  std::uint8_t last[8] = {};          // what it sent last (event-driven and acyclic: send on change)
  std::uint8_t last_len = 0;
  bool sent_once = false;
  hal::timestamp_ns last_sent = -1;
  hal::timestamp_ns last_rx = -1;     // RPDO deadline: starts with the first RPDO
  bool rx_pending = false;            // synchronous RPDO: acted on at the next SYNC
  std::uint8_t rx[8] = {};
  std::uint8_t rx_len = 0;
  bool length_error = false;          // RPDO of the wrong length reported (once per episode)
  bool valid() const { return (cob_id & kPdoInvalid) == 0; }
};

struct Identity {
  std::uint32_t vendor_id = 0, product_code = 0, revision = 0, serial = 0;
};

struct Node {
  std::uint8_t id = 0;
  bool powered = true;
  Identity identity;
  // NMT. A state change waits nmt_delay_ms (a drive busy elsewhere; 0: at once).
  std::uint8_t nmt = nmt::kPreOperational;
  std::uint8_t pending_nmt = 0;  // 0: none
  hal::timestamp_ns pending_nmt_at = 0;
  std::uint16_t nmt_delay_ms = 0;
  bool state_changed = false;  // heartbeat sent at once on a change of state, as CANopenNode does
  // Heartbeat producer (0x1017) and consumer of the master (0x1016 sub 1: node << 16 | ms).
  std::uint16_t heartbeat_ms = 100;
  hal::timestamp_ns next_heartbeat = 0;
  bool silent = false;
  std::uint8_t consumer_node = 0;
  std::uint16_t consumer_ms = 0;
  hal::timestamp_ns last_master_heartbeat = -1;  // monitoring starts with the first heartbeat
  // Master supervision and faults.
  std::int16_t comm_loss_option = 1;  // 0x6007; 1 (fault) is the usual factory default
  int comm_losses = 0;
  bool fault_held = false;
  std::uint16_t error_code = 0;     // 0x603F
  std::uint8_t error_register = 0;  // 0x1001
  bool emcy_pending = false;        // raised in Stopped: sent once the node may speak again
  std::uint8_t pending_emcy[8] = {};
  // CiA 402.
  Power power = Power::NotReadyToSwitchOn;
  std::uint16_t controlword = 0;
  std::int8_t mode = 0;          // 0x6060: no mode until the master selects one
  std::int8_t mode_display = 0;  // 0x6061: follows 0x6060 after mode_delay_ms
  hal::timestamp_ns mode_switch_at = -1;
  std::uint16_t mode_delay_ms = 0;
  bool mode_follows = true;  // test hook: false, the drive never takes the new mode
  std::int16_t quick_stop_option = 2;  // 0x605A: 2 = quick-stop ramp, then switch on disabled
  std::uint32_t profile_accel = 0;     // 0x6083, counts/s^2; 0: immediate
  std::uint32_t quick_stop_decel = 0;  // 0x6085, counts/s^2; 0: immediate
  std::int32_t target_velocity = 0, velocity = 0, target_position = 0;
  double position = 0;
  double speed = 0;  // counts/s, the motor's actual (ramped) speed
  bool external = false;
  std::uint16_t refused = 0;
  // PDOs.
  Pdo rpdo[kPdos];
  Pdo tpdo[kPdos];
  // SDO server: a segmented upload in progress (0x1008).
  bool seg_active = false;
  std::uint16_t seg_index = 0;
  std::uint8_t seg_sub = 0;
  std::uint8_t seg_offset = 0;
  std::uint8_t seg_toggle = 0;
};

// Objects a PDO may carry: size in bits, and the direction (receive: master to drive).
int mappable_bits(std::uint16_t index, bool receive);

const char* device_name();
bool writable(std::uint16_t index, std::uint8_t sub);  // by SDO, if the object exists  // 0x1008, longer than 4 bytes: read by segmented upload

}  // namespace robot::sim::drive_twin
