#include "hal_sim/diff_drive_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace robot::sim {

namespace {
// A normal draw limited to +-3 sigma: a tolerance, not an unbounded tail.
double draw(SimRng& rng, double sigma) { return sigma * std::clamp(rng.normal(), -3.0, 3.0); }
}  // namespace

void DiffDriveModel::configure(const DiffDriveModelParams& p, std::uint64_t seed, const BasePose& start) {
  params_ = p;
  truth_ = DiffDriveTruth{};
  truth_.pose = start;
  rng_.reseed(seed);
  geometry_ = DiffDriveGeometry{};
  geometry_.wheel_radius_m[0] = geometry_.wheel_radius_m[1] = p.wheel_radius_m;
  geometry_.track_width_m = p.wheel_separation_m;
  if (p.errors.enabled) {
    // Their own stream: the white slip noise is the same with the errors on or off.
    SimRng geometry_rng(seed ^ 0x6E0E7A1CULL);
    const DiffDriveErrors& e = p.errors;
    for (double& r : geometry_.wheel_radius_m)
      r = p.wheel_radius_m * (1.0 + e.wheel_radius_error + draw(geometry_rng, e.wheel_radius_error_std));
    geometry_.track_width_m =
        p.wheel_separation_m * (1.0 + e.track_width_error + draw(geometry_rng, e.track_width_error_std));
    geometry_.turn_slip_per_radps = e.turn_slip_per_radps;
  }
}

void DiffDriveModel::step(double dt_s, double target_left_radps, double target_right_radps) {
  const double targets[2] = {std::clamp(target_left_radps, -params_.max_wheel_rate_radps, params_.max_wheel_rate_radps),
                             std::clamp(target_right_radps, -params_.max_wheel_rate_radps, params_.max_wheel_rate_radps)};
  const double alpha = params_.motor_time_constant_s > 0 ? 1.0 - std::exp(-dt_s / params_.motor_time_constant_s) : 1.0;
  const double max_dw = params_.max_wheel_accel_radps2 * dt_s;
  double floor_speed[2];
  for (int i = 0; i < 2; ++i) {
    const double lagged = truth_.wheel_rate_radps[i] + alpha * (targets[i] - truth_.wheel_rate_radps[i]);
    const double dw = std::clamp(lagged - truth_.wheel_rate_radps[i], -max_dw, max_dw);
    truth_.wheel_rate_radps[i] += dw;
    truth_.wheel_angle_rad[i] += truth_.wheel_rate_radps[i] * dt_s;
    truth_.encoder_counts[i] = static_cast<std::int64_t>(
        std::floor(truth_.wheel_angle_rad[i] / (2.0 * std::numbers::pi) * params_.encoder_counts_per_rev));
    // Slip: the floor moves by a noisy fraction of what the wheel, on its true radius, rolls.
    floor_speed[i] = truth_.wheel_rate_radps[i] * geometry_.wheel_radius_m[i] * (1.0 + params_.wheel_slip_std * rng_.normal());
  }
  const double v = 0.5 * (floor_speed[0] + floor_speed[1]);
  const double w_kinematic = (floor_speed[1] - floor_speed[0]) / geometry_.track_width_m;
  // Skid on turning: the tyres scrub sideways and the body turns less than the wheels say.
  const double skid = std::min(geometry_.turn_slip_per_radps * std::abs(w_kinematic), params_.errors.max_turn_slip);
  const double w = w_kinematic * (1.0 - skid);
  const double yaw_mid = truth_.pose.yaw_rad + 0.5 * w * dt_s;
  truth_.pose.x_m += v * std::cos(yaw_mid) * dt_s;
  truth_.pose.y_m += v * std::sin(yaw_mid) * dt_s;
  truth_.pose.yaw_rad = std::remainder(truth_.pose.yaw_rad + w * dt_s, 2.0 * std::numbers::pi);
  truth_.linear_mps = v;
  truth_.angular_radps = w;
  truth_.distance_m += std::abs(v) * dt_s;
}

}  // namespace robot::sim
