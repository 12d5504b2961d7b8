#include "hal_sim/sensors/sim_imu.hpp"

#include <algorithm>
#include <cmath>

namespace robot::sim {

namespace {
constexpr double kGravity = 9.80665;
}

SimImu::SimImu(const ImuSpec& spec, std::uint64_t seed) : spec_(spec), rng_(seed ^ 0x1A1A1A1A1ULL) {}

hal::Status SimImu::configure() noexcept {
  if (spec_.rate_hz <= 0) return hal::Status::InvalidArgument;
  for (double& b : gyro_bias_) b = spec_.gyro_bias_initial * rng_.normal();
  for (double& b : accel_bias_) b = 0.02 * rng_.normal();
  return configured();
}

hal::Status SimImu::read(hal::ImuSample& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  return queue_.try_pop(out) ? hal::Status::Ok : hal::Status::NoData;
}

void SimImu::sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (!active()) return;
  if (next_sample_ns_ < 0) next_sample_ns_ = now;
  if (now < next_sample_ns_) return;
  capture(now, truth);
  const hal::timestamp_ns period = hal::period_from_rate_hz(spec_.rate_hz);
  next_sample_ns_ += period;
  if (next_sample_ns_ <= now) next_sample_ns_ = now + period;  // the physics thread skipped periods: no burst
}

void SimImu::capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (!active()) return;
  const double dt = last_ns_ < 0 ? 1.0 / spec_.rate_hz : hal::to_seconds(now - last_ns_);
  // The rate the sensor reports is the mean over its sample interval: the yaw change divided by the
  // interval, so integrating the (noise-free) gyro reproduces the true heading exactly.
  double yaw_rate = truth.angular_radps;
  if (last_ns_ >= 0 && dt > 0) yaw_rate = std::remainder(truth.pose.yaw_rad - last_yaw_, 2 * M_PI) / dt;
  last_yaw_ = truth.pose.yaw_rad;
  last_ns_ = now;

  // Body-frame kinematics at the mount point (lever arm r from base_link).
  const Eigen::Vector3d r(spec_.mount.x_m, spec_.mount.y_m, spec_.mount.z_m);
  const double v = truth.linear_mps, w = yaw_rate, a = truth.linear_accel_mps2, alpha = truth.angular_accel_radps2;
  const Eigen::Vector3d omega_base(0, 0, w);
  const Eigen::Vector3d accel_base(a - w * w * r.x() - alpha * r.y(), v * w + alpha * r.x() - w * w * r.y(), kGravity);
  const Eigen::Matrix3d R_base_imu = spec_.mount.base_to_link().linear();
  const Eigen::Vector3d gyro = R_base_imu.transpose() * omega_base;
  const Eigen::Vector3d acc = R_base_imu.transpose() * accel_base;

  hal::ImuSample s;
  s.timestamp_ns = now;
  s.sequence = ++seq_;
  s.device_id = spec_.device_id;
  const double sg = spec_.gyro_noise_density * std::sqrt(spec_.rate_hz);
  const double sa = spec_.accel_noise_density * std::sqrt(spec_.rate_hz);
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] += spec_.gyro_bias_walk * std::sqrt(dt) * rng_.normal();
    accel_bias_[i] += spec_.accel_bias_walk * std::sqrt(dt) * rng_.normal();
    double g = gyro[i] + gyro_bias_[i] + sg * rng_.normal();
    double f = acc[i] + accel_bias_[i] + sa * rng_.normal();
    if (std::abs(g) > spec_.gyro_range_radps || std::abs(f) > spec_.accel_range_mps2) s.saturated = true;
    s.rate_of_turn_radps[i] = std::clamp(g, -spec_.gyro_range_radps, spec_.gyro_range_radps);
    s.acceleration_mps2[i] = std::clamp(f, -spec_.accel_range_mps2, spec_.accel_range_mps2);
  }
  const Eigen::Quaterniond q(Eigen::AngleAxisd(truth.pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_base_imu);
  s.orientation_xyzw[0] = q.x();
  s.orientation_xyzw[1] = q.y();
  s.orientation_xyzw[2] = q.z();
  s.orientation_xyzw[3] = q.w();
  s.has_orientation = true;
  if (s.saturated) counters_.increment(Counter::Saturated);
  if (queue_.try_push(s)) {
    counters_.increment(Counter::Samples);
  } else {
    counters_.increment(Counter::Overflows);
  }
}

}  // namespace robot::sim
