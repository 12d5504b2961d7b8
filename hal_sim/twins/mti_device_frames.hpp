#pragma once
// What an MTi reports for a motion the simulator gives in REP-103 (world ENU, body x forward,
// y left, z up). Written with rotation matrices, not with the driver's quaternion products, so
// that a mistake in one of the two conversions cannot cancel the same mistake in the other.
//   ENU: earth east-north-up, body as REP-103 (the MTi 100-series default).
//   NWU: earth north-west-up, same body (the default of the 2008-generation MTi/MTx).
//   NED: earth north-east-down, body x forward, y right, z down.
#include "drivers/hal/imu_sample.hpp"

namespace robot::sim {

enum class MtiFrame : std::uint8_t { Enu, Ned, Nwu };

struct MtiDeviceMotion {
  double rotation[3][3];   // body -> earth, both in the device's convention
  double quaternion_wxyz[4];  // the same rotation, w >= 0
  double rate_of_turn[3];  // rad/s in the device's body frame
  double acceleration[3];  // m/s^2 in the device's body frame
  double magnetic[3];      // a.u. in the device's body frame (a fixed earth field)
  double euler_deg[3];     // roll, pitch, yaw: earth->body as Rz(yaw) Ry(pitch) Rx(roll)
};

MtiDeviceMotion to_device_frame(const hal::ImuSample& rep103, MtiFrame frame);

}  // namespace robot::sim
