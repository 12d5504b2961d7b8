#pragma once
// Byte-level twins of CiA 402 wheel drives on a CAN bus (one end of a socketpair carrying
// struct can_frame, or a vcan socket): per node an NMT slave, heartbeat producer, expedited SDO
// server over a small object dictionary, one RPDO and two TPDOs whose COB-IDs and mappings the
// master sets over SDO (CiA 301 procedure; the defaults are RPDO1 = controlword + target velocity,
// TPDO1 = statusword + position actual, TPDO2 = velocity actual, TPDOs sent on SYNC); the 402 power
// state machine; EMCY on faults. Like a real drive it watches its master: a heartbeat consumer
// (0x1016) and an RPDO deadline (0x1400 sub 5); when either expires it sends EMCY and reacts as
// 0x6007 says (quick stop, disable voltage or fault), with nothing from the master needed. Faults
// (held or one-shot), a silent heartbeat, a reboot and bus-off can be injected. The motor either
// follows its target itself, ramped by the profile acceleration (0x6083) and the quick-stop
// deceleration (0x6085), or takes its position and velocity from the simulated base (set_actual).
// Stepped by the simulator or by `robot hil-twins` in a process of its own.
#include <cstdint>
#include <vector>

#include "drivers/hal/time.hpp"

namespace robot::sim {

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

  // Test hooks: another configuration's mapping, an object whose writes are refused (0: none).
  void set_tpdo_mapping(std::uint8_t node, int which, const std::vector<std::uint32_t>& entries);
  void refuse_object(std::uint8_t node, std::uint16_t index);
  std::vector<std::uint32_t> tpdo_mapping(std::uint8_t node, int which) const;
  std::vector<std::uint32_t> rpdo_mapping(std::uint8_t node) const;

  std::uint16_t statusword(std::uint8_t node) const;
  std::int32_t target_velocity(std::uint8_t node) const;  // counts/s, as commanded
  std::int32_t position(std::uint8_t node) const;         // counts
  std::uint8_t nmt_state(std::uint8_t node) const;        // 0x7F pre-op, 0x05 operational, 0x04 stopped

 private:
  enum class Power : std::uint8_t { SwitchOnDisabled, ReadyToSwitchOn, SwitchedOn, OperationEnabled, QuickStop, Fault };
  struct Pdo {
    std::uint32_t cob_id = 0;  // bit 31 set: invalid
    std::uint8_t transmission = 0xFF;
    std::uint8_t count = 0;
    std::uint32_t map[8] = {};  // index << 16 | sub << 8 | bits
  };
  struct Node {
    std::uint8_t id = 0;
    bool powered = true;
    bool fault_held = false;
    // Master supervision: heartbeat consumer (0x1016 sub 1: node << 16 | ms) and RPDO deadline.
    std::uint8_t consumer_node = 0;
    std::uint16_t consumer_ms = 0;
    hal::timestamp_ns last_master_heartbeat = -1;  // monitoring starts with the first heartbeat
    std::uint16_t rpdo_deadline_ms = 0;
    hal::timestamp_ns last_rpdo = -1;
    std::int16_t comm_loss_option = 1;             // 0x6007; 1 (fault) is the usual factory default
    bool comm_lost = false;
    int comm_losses = 0;
    std::uint32_t profile_accel = 0;                // 0x6083, counts/s^2; 0: immediate
    std::uint32_t quick_stop_decel = 0;             // 0x6085, counts/s^2; 0: immediate
    std::uint8_t nmt = 0x7F;
    Power power = Power::SwitchOnDisabled;
    std::uint16_t controlword = 0;
    std::int32_t target_velocity = 0, velocity = 0;
    double position = 0;
    double speed = 0;  // counts/s, the motor's actual (ramped) speed
    std::uint16_t heartbeat_ms = 100;
    hal::timestamp_ns next_heartbeat = 0;
    bool silent = false;
    std::int8_t mode = 3;  // profile velocity
    bool external = false;
    std::uint16_t refused = 0;
    Pdo rpdo;
    Pdo tpdo[2];
  };
  Node* node(std::uint8_t id);
  const Node* node(std::uint8_t id) const;
  void send(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc);
  void on_frame(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc, hal::timestamp_ns now);
  void on_controlword(Node& n, std::uint16_t cw);
  void reset_objects(Node& n);
  void supervise_master(Node& n, hal::timestamp_ns now);
  void move_motor(Node& n, double dt);
  void emcy(const Node& n, std::uint16_t code, std::uint8_t error_register);
  void on_sdo(Node& n, const std::uint8_t* d);
  // Object dictionary access shared by SDO and PDOs; return 0 or a CiA 301 abort code.
  std::uint32_t read_object(const Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint8_t& size) const;
  std::uint32_t write_object(Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t value);
  std::uint32_t write_pdo_parameter(Pdo& pdo, bool mapping, bool receive, std::uint8_t sub, std::uint32_t value);
  void send_tpdo(const Node& n, const Pdo& pdo);
  void on_rpdo(Node& n, const std::uint8_t* d, std::uint8_t dlc);
  std::uint16_t statusword_of(const Node& n) const;

  int fd_;
  bool bus_off_ = false;
  std::vector<Node> nodes_;
  hal::timestamp_ns last_ = -1;
};

}  // namespace robot::sim
