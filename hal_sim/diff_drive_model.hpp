#pragma once
// Physics of a simulated differential-drive base: first-order motor lag towards the commanded
// wheel rate, a wheel acceleration limit, multiplicative slip between wheel and floor, and
// quantised encoders counting wheel (not floor) rotation, like a CiA 402 drive's position actual.
#include <cstdint>

#include "hal_sim/sim_rng.hpp"

namespace robot::sim {

struct DiffDriveModelParams {
  double wheel_radius_m = 0.1;
  double wheel_separation_m = 0.45;
  double motor_time_constant_s = 0.05;
  double max_wheel_accel_radps2 = 20.0;
  double max_wheel_rate_radps = 15.0;  // the drives' own saturation
  double wheel_slip_std = 0.02;        // relative floor-speed noise per wheel, white per step
  double encoder_counts_per_rev = 16384;
};

struct BasePose {
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
};

struct DiffDriveTruth {
  BasePose pose;
  double linear_mps = 0;
  double angular_radps = 0;
  double wheel_rate_radps[2] = {0, 0};  // actual motor shaft rates after the gearbox
  double wheel_angle_rad[2] = {0, 0};   // exact wheel rotation
  std::int64_t encoder_counts[2] = {0, 0};
  double distance_m = 0;
};

class DiffDriveModel {
 public:
  void configure(const DiffDriveModelParams& p, std::uint64_t seed, const BasePose& start);
  // Advances the physics by dt_s with the given wheel rate targets (rad/s).
  void step(double dt_s, double target_left_radps, double target_right_radps);
  const DiffDriveTruth& truth() const { return truth_; }
  const DiffDriveModelParams& params() const { return params_; }

 private:
  DiffDriveModelParams params_;
  DiffDriveTruth truth_;
  SimRng rng_;
};

}  // namespace robot::sim
