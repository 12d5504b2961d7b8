#pragma once
// Byte-level twins of CiA 402 wheel drives on a CAN bus (one end of a socketpair carrying
// struct can_frame, or a vcan socket): per node an NMT slave, heartbeat producer, expedited SDO
// server over a small object dictionary, RPDO1 (controlword + target velocity) and, on SYNC,
// TPDO1 (statusword + position actual) and TPDO2 (velocity actual); the 402 power state machine;
// EMCY on faults. Faults and a silent heartbeat can be injected. Stepped by the simulator.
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

  // Handles every frame the master sent, advances the drives by dt, sends heartbeats when due.
  void step(hal::timestamp_ns now);

  void inject_fault(std::uint8_t node, std::uint16_t emcy_code);
  void silence_heartbeat(std::uint8_t node, bool silent);

  std::uint16_t statusword(std::uint8_t node) const;
  std::int32_t target_velocity(std::uint8_t node) const;  // counts/s, as commanded
  std::int32_t position(std::uint8_t node) const;         // counts
  std::uint8_t nmt_state(std::uint8_t node) const;        // 0x7F pre-op, 0x05 operational, 0x04 stopped

 private:
  enum class Power : std::uint8_t { SwitchOnDisabled, ReadyToSwitchOn, SwitchedOn, OperationEnabled, QuickStop, Fault };
  struct Node {
    std::uint8_t id = 0;
    std::uint8_t nmt = 0x7F;
    Power power = Power::SwitchOnDisabled;
    std::uint16_t controlword = 0;
    std::int32_t target_velocity = 0, velocity = 0;
    double position = 0;
    std::uint16_t heartbeat_ms = 100;
    hal::timestamp_ns next_heartbeat = 0;
    bool silent = false;
    std::int8_t mode = 3;  // profile velocity
  };
  Node* node(std::uint8_t id);
  const Node* node(std::uint8_t id) const;
  void send(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc);
  void on_frame(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc, hal::timestamp_ns now);
  void on_controlword(Node& n, std::uint16_t cw);
  void on_sdo(Node& n, const std::uint8_t* d);
  std::uint16_t statusword_of(const Node& n) const;

  int fd_;
  std::vector<Node> nodes_;
  hal::timestamp_ns last_ = -1;
};

}  // namespace robot::sim
