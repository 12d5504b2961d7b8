#pragma once
// Physics of a simulated differential-drive base: first-order motor lag towards the commanded
// wheel rate, a wheel acceleration limit, the systematic errors of a real base (true wheel radii
// and track width that differ from the nominal geometry the robot's odometry assumes, and skid on
// turns), white multiplicative slip between wheel and floor, and quantised encoders counting wheel
// (not floor) rotation, like a CiA 402 drive's position actual.
#include <cstdint>

#include "hal_sim/sim_rng.hpp"

namespace robot::sim {

// What a real base does that its nominal geometry does not say. The true geometry is drawn once per
// seed at configure() (from its own random stream, so switching the errors off leaves the white
// slip noise unchanged); the robot's odometry, configured from the nominal geometry, never sees it.
// Errors are relative (0.01 = 1 %).
struct DiffDriveErrors {
  bool enabled = true;
  // Both tyres roll on a smaller radius than nominal under the robot's weight (compression).
  double wheel_radius_error = -0.005;
  // Each wheel's own deviation (tolerance, wear, pressure), 1 sigma, drawn per wheel; at most 3 sigma.
  double wheel_radius_error_std = 0.004;
  // The effective track (between the tyres' contact-patch centres of pressure) is wider than the
  // nominal wheel separation, so the wheels' kinematics over-state the turn rate.
  double track_width_error = 0.02;
  double track_width_error_std = 0.005;  // 1 sigma, drawn; at most 3 sigma
  // Skid on turning: the floor's yaw rate falls short of the wheels' kinematic yaw rate by this
  // fraction per rad/s of that rate (0.03: 3 % at 1 rad/s), at most max_turn_slip.
  double turn_slip_per_radps = 0.03;
  double max_turn_slip = 0.3;
};

struct DiffDriveModelParams {
  double wheel_radius_m = 0.1;         // nominal, as the robot file says
  double wheel_separation_m = 0.45;    // nominal
  double motor_time_constant_s = 0.05;
  double max_wheel_accel_radps2 = 20.0;
  double max_wheel_rate_radps = 15.0;  // the drives' own saturation
  double wheel_slip_std = 0.02;        // relative floor-speed noise per wheel, white per step
  double encoder_counts_per_rev = 16384;
  DiffDriveErrors errors;
};

// The base's true geometry (drawn at configure()).
struct DiffDriveGeometry {
  double wheel_radius_m[2] = {0.1, 0.1};  // left, right
  double track_width_m = 0.45;
  double turn_slip_per_radps = 0;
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
  const DiffDriveModelParams& params() const { return params_; }  // nominal geometry
  const DiffDriveGeometry& true_geometry() const { return geometry_; }

 private:
  DiffDriveModelParams params_;
  DiffDriveGeometry geometry_;
  DiffDriveTruth truth_;
  SimRng rng_;
};

}  // namespace robot::sim
