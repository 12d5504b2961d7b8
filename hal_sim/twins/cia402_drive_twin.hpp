#pragma once
// Byte-level twins of CiA 402 wheel drives on a CAN bus (one end of a socketpair carrying
// struct can_frame, or a vcan socket), as strict as CiA 301/402 make a real drive:
// - NMT: pre-operational after boot; SDO only in pre-operational and operational, PDOs only in
//   operational, no EMCY in stopped; reset node restores every object, reset communication the
//   communication objects (0x1000-0x1FFF), both reboot (boot-up message, pre-operational).
// - SDO server: expedited transfers with length and sub-index checks and CiA 301 abort codes,
//   segmented upload (0x1008), no answer to a client's abort; 29-bit and RTR frames are ignored.
// - Objects: 0x1000, 0x1001, 0x1008, 0x1016, 0x1017, 0x1018 identity, 4 RPDOs and 4 TPDOs (all
//   valid by default, as many drives ship), 0x603F, 0x6040/41, 0x605A, 0x6060 (validated against
//   0x6502) / 0x6061, 0x6064, 0x606C, 0x607A, 0x6083, 0x6085, 0x60FF, 0x6502.
// - PDOs: COB-ID flags kept (bit 30 must say "no RTR": this drive serves none), TPDO transmission
//   types 0 (on SYNC when changed), 1-240 (every n-th SYNC), 254/255 (on change, inhibit time,
//   event timer); synchronous RPDOs acted on at the next SYNC; RPDOs of the wrong length reported.
// - The full 402 power state machine, fault reaction included; motion only in the mode selected.
// Like a real drive it watches its master: a heartbeat consumer (0x1016) and an RPDO deadline
// (0x1400 sub 5); when either expires, or NMT stops or resets it while enabled, it sends EMCY and
// reacts as 0x6007 says (quick stop, disable voltage or fault), with nothing from the master
// needed. Faults (held or one-shot), a silent heartbeat, a reboot, a slow NMT, a mode that takes
// time to switch, another identity and bus-off can be injected. The motor either follows its
// target itself, ramped by 0x6083 / 0x6085, or takes its position and velocity from the simulated
// base (set_actual). Stepped by the simulator or by `robot hil-twins` in a process of its own.
#include <cstdint>
#include <vector>

#include "drivers/hal/time.hpp"
#include "hal_sim/twins/drive_twin_node.hpp"

namespace robot::sim {

// The identity (0x1018) the twins report unless told otherwise. The vendor ID is not one CiA
// assigned to anybody we know of: it spells "RBTD".
constexpr std::uint32_t kTwinVendorId = 0x52425444, kTwinProductCode = 0x00000402;

class Cia402DriveTwin {
 public:
  // Takes the bus end (a descriptor carrying struct can_frame); nodes are 1..127.
  Cia402DriveTwin(int bus_fd, std::vector<std::uint8_t> nodes);
  ~Cia402DriveTwin();
  Cia402DriveTwin(const Cia402DriveTwin&) = delete;
  Cia402DriveTwin& operator=(const Cia402DriveTwin&) = delete;

  // Another master connection on the same bus (a restarted robotd): the drives keep their state,
  // as real drives do when their master goes away and comes back. Takes ownership of fd.
  void attach(int bus_fd);

  // Handles every frame the master sent, advances the drives by dt, sends heartbeats when due.
  void step(hal::timestamp_ns now);

  // A fault with its EMCY (error register 0x01: generic error). held: the cause persists and a
  // fault reset is refused until release_fault().
  void inject_fault(std::uint8_t node, std::uint16_t emcy_code, bool held = false);
  void release_fault(std::uint8_t node);
  // An EMCY with error register 0 (a warning: the drive keeps running).
  void inject_warning(std::uint8_t node, std::uint16_t emcy_code);
  // Power cycle: every object back to its default, pre-operational, boot-up message sent.
  void reboot(std::uint8_t node);
  // An unpowered node (still booting, say) neither hears nor sends; powering it on boots it.
  void set_powered(std::uint8_t node, bool on);
  // How often the node lost its master (heartbeat or RPDO deadline) and reacted by itself.
  int communication_losses(std::uint8_t node) const;
  // A drive's firmware runs on its own processor and never misses its tick; a twin process shares
  // the robot PC and may be descheduled (a loaded or frozen machine). Time it was not running for
  // is time it could not watch the bus: its owner moves the master's deadlines on by it, so that
  // only silence the twin was awake for counts as a lost master.
  void skip_unobserved(hal::duration_ns unseen);
  std::uint64_t own_stalls() const { return own_stalls_; }
  std::int32_t velocity(std::uint8_t node) const;  // counts/s, actual
  // The speed the drive's profile asks of its motor (counts/s): the target, ramped, or the
  // quick-stop ramp to zero. What drives the simulated base in a HIL run.
  double motor_speed(std::uint8_t node) const;
  void silence_heartbeat(std::uint8_t node, bool silent);
  // The controller's view of a bus-off: an error frame (CAN_ERR_BUSOFF), frames dropped both ways
  // until bus_restart(), which sends CAN_ERR_RESTARTED.
  void inject_bus_off();
  void bus_restart();

  // Hands motion to the simulator: from now on the node reports this position and velocity
  // (counts, counts/s) instead of integrating its target.
  void set_actual(std::uint8_t node, double position_counts, std::int32_t velocity_counts_per_s);
  bool enabled(std::uint8_t node) const;  // operation enabled: the motor follows its target

  // Real variations. Another drive's identity (0x1018 subs 1 and 2; survives reboots).
  void set_identity(std::uint8_t node, std::uint32_t vendor_id, std::uint32_t product_code);
  // NMT commands take effect `ms` later (the node answers SDOs as its old state allows meanwhile).
  void set_nmt_delay(std::uint8_t node, std::uint16_t ms);
  // 0x6061 shows a newly selected mode `ms` after 0x6060 was written; follows = false: never.
  void set_mode_switch(std::uint8_t node, std::uint16_t delay_ms, bool follows = true);

  // Test hooks: another configuration's mapping, an object whose writes are refused (0: none).
  void set_tpdo_mapping(std::uint8_t node, int which, const std::vector<std::uint32_t>& entries);
  void refuse_object(std::uint8_t node, std::uint16_t index);
  std::vector<std::uint32_t> tpdo_mapping(std::uint8_t node, int which) const;
  std::vector<std::uint32_t> rpdo_mapping(std::uint8_t node, int which = 0) const;
  std::uint32_t tpdo_cob_id(std::uint8_t node, int which) const;
  std::uint32_t rpdo_cob_id(std::uint8_t node, int which) const;

  std::uint16_t statusword(std::uint8_t node) const;
  std::int32_t target_velocity(std::uint8_t node) const;  // counts/s, as commanded
  std::int32_t position(std::uint8_t node) const;         // counts
  std::uint8_t nmt_state(std::uint8_t node) const;        // 0x7F pre-op, 0x05 operational, 0x04 stopped
  std::int8_t mode_display(std::uint8_t node) const;      // 0x6061

 private:
  using Node = drive_twin::Node;
  using Pdo = drive_twin::Pdo;
  Node* node(std::uint8_t id);
  const Node* node(std::uint8_t id) const;
  void send(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc);
  void on_frame(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc, hal::timestamp_ns now);
  // NMT (cia402_drive_twin.cpp).
  void on_nmt(Node& n, std::uint8_t command, hal::timestamp_ns now);
  void apply_nmt(Node& n, std::uint8_t command, hal::timestamp_ns now);
  void boot(Node& n, bool application_too);
  void abort_connection(Node& n, std::uint16_t emcy_code);
  void supervise_master(Node& n, hal::timestamp_ns now);
  void communication_lost(Node& n, std::uint16_t emcy_code);
  void emcy(Node& n, std::uint16_t code, std::uint8_t error_register);
  // CiA 402 power state machine and motor (drive_twin_power.cpp).
  void on_controlword(Node& n, std::uint16_t cw);
  void fault(Node& n, std::uint16_t code);
  void move_motor(Node& n, double dt, hal::timestamp_ns now);
  std::uint16_t statusword_of(const Node& n) const;
  // Object dictionary (drive_twin_objects.cpp); 0 or a CiA 301 abort code.
  std::uint32_t read_object(const Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint8_t& size) const;
  std::uint32_t write_object(Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t value, hal::timestamp_ns now);
  std::uint32_t write_pdo_parameter(Pdo& pdo, bool mapping, bool receive, std::uint8_t sub, std::uint32_t value);
  void reset_communication_objects(Node& n);
  void reset_application_objects(Node& n);
  // SDO server (drive_twin_sdo.cpp).
  void on_sdo(Node& n, const std::uint8_t* data, std::uint8_t dlc, hal::timestamp_ns now);
  // PDOs (drive_twin_pdo.cpp).
  void on_sync(Node& n, hal::timestamp_ns now);
  void on_rpdo(Node& n, Pdo& pdo, const std::uint8_t* data, std::uint8_t dlc, hal::timestamp_ns now);
  void apply_rpdo(Node& n, const Pdo& pdo, const std::uint8_t* data, hal::timestamp_ns now);
  void send_due_tpdos(Node& n, hal::timestamp_ns now);
  std::uint8_t tpdo_payload(const Node& n, const Pdo& pdo, std::uint8_t* data) const;

  int fd_;
  bool bus_off_ = false;
  std::vector<Node> nodes_;
  hal::timestamp_ns last_ = -1;
  std::uint64_t own_stalls_ = 0;
};

}  // namespace robot::sim
