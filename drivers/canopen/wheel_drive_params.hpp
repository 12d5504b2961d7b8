#pragma once
// What the robot file says about its two CiA 402 wheel drives (the `canopen:` section).
#include <cstdint>

namespace robot::drivers::canopen {

struct WheelDriveParams {
  std::uint8_t left_node = 1, right_node = 2;
  // The drives' identity (0x1018 sub 1 vendor ID, sub 2 product code), checked at every set-up:
  // another device at the node ID is refused. The defaults are hal_sim's drive twins'.
  std::uint32_t vendor_id = 0x52425444, product_code = 0x00000402;
  double counts_per_motor_rev = 4096;
  double gear_ratio = 20;                // motor revolutions per wheel revolution
  int left_sign = 1, right_sign = -1;    // mirrored mounting: forward is opposite motor directions
  double heartbeat_timeout_s = 0.3;      // producers send every 0.1 s
  int tpdo_missed_limit = 5;             // SYNC cycles without a TPDO before the drive counts as lost
  // The drives' supervision of robotd: its heartbeat (node master_node, every period) and its RPDOs.
  std::uint8_t master_node = 127;
  double master_heartbeat_period_s = 0.05;
  double master_heartbeat_timeout_s = 0.15;  // the drives' consumer time
  double rpdo_timeout_s = 0.08;              // the drives' RPDO deadline (RPDOs come every cycle)
  double quick_stop_decel_radps2 = 50;       // wheel deceleration of a quick stop (0x6085)
  double profile_accel_radps2 = 60;          // wheel acceleration limit in the drive (0x6083)
  double startup_retry_s = 1.0;
  double mode_switch_timeout_s = 0.5;        // how long 0x6061 may take to show the mode written to 0x6060
  std::uint16_t device_id = 1;
};

}  // namespace robot::drivers::canopen
