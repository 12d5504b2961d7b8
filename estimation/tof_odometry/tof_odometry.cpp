#include "estimation/tof_odometry/tof_odometry.hpp"

#include <algorithm>
#include <cmath>

namespace robot::tof {

void TofOdometry::configure(const TofOdometryParams& p) {
  p_ = p;
  ego_.configure(p.intrinsics, p.base_to_optical, p.ego);
  ekf_.configure(p.ekf);
}

void TofOdometry::reset(const PlanarPose& start, std::int64_t t_ns) {
  ego_.reset();
  ekf_.reset(start.x_m, start.y_m, start.yaw_rad, t_ns);
  camera_ = start;
  camera_3d_ = Eigen::Isometry3d::Identity();
  camera_3d_.translation() = Eigen::Vector3d(start.x_m, start.y_m, 0);
  camera_3d_.linear() = Eigen::AngleAxisd(start.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  have_rate_ = have_imu_ = have_wheels_ = false;
  counters_ = {};
  last_ = {};
}

void TofOdometry::bring_filter_to(std::int64_t t_ns) noexcept {
  // Zero-order hold of the last IMU sample up to an observation's time.
  if (have_imu_ && t_ns > ekf_.time_ns()) ekf_.predict(gz_, ax_, ay_, t_ns);
}

void TofOdometry::on_imu(const hal::ImuSample& s) noexcept {
  const Eigen::Vector3d w = p_.base_from_imu * Eigen::Vector3d(s.rate_of_turn_radps[0], s.rate_of_turn_radps[1], s.rate_of_turn_radps[2]);
  const Eigen::Vector3d a = p_.base_from_imu * Eigen::Vector3d(s.acceleration_mps2[0], s.acceleration_mps2[1], s.acceleration_mps2[2]);
  if (!w.allFinite() || !a.allFinite()) return;
  // The sample holds from the previous one to this one: integrate with the previous reading, then switch.
  if (have_imu_) ekf_.predict(gz_, ax_, ay_, s.timestamp_ns);
  gz_ = w.z();
  ax_ = a.x();
  ay_ = a.y();
  if (!have_imu_ && s.timestamp_ns > ekf_.time_ns()) ekf_.predict(gz_, ax_, ay_, s.timestamp_ns);
  have_imu_ = true;
  ++counters_.imu_samples;
}

void TofOdometry::on_wheels(const hal::WheelState& w) noexcept {
  if (!p_.use_wheels) return;
  if (have_wheels_ && w.timestamp_ns > last_wheels_.timestamp_ns) {
    const double dt = static_cast<double>(w.timestamp_ns - last_wheels_.timestamp_ns) * 1e-9;
    const double dl = w.position_rad[hal::kLeft] - last_wheels_.position_rad[hal::kLeft];
    const double dr = w.position_rad[hal::kRight] - last_wheels_.position_rad[hal::kRight];
    const double v = p_.wheel_radius_m * (dl + dr) / (2 * dt);
    const double om = p_.wheel_radius_m * (dr - dl) / (p_.wheel_separation_m * dt);
    if (std::isfinite(v) && std::isfinite(om) && dt < 0.5) {
      bring_filter_to(w.timestamp_ns);
      if (ekf_.observe_wheels(v, om, p_.wheel_sigma_mps, p_.wheel_sigma_radps) >= 0) ++counters_.wheel_updates;
    }
  }
  last_wheels_ = w;
  have_wheels_ = true;
}

void TofOdometry::integrate_camera(const PlanarDelta& d) noexcept {
  const double c = std::cos(camera_.yaw_rad), s = std::sin(camera_.yaw_rad);
  camera_.x_m += c * d.dx_m - s * d.dy_m;
  camera_.y_m += s * d.dx_m + c * d.dy_m;
  camera_.yaw_rad = std::remainder(camera_.yaw_rad + d.dyaw_rad, 2.0 * M_PI);
}

const TofMotion& TofOdometry::on_tof(const hal::TofFrame& f) noexcept {
  last_ = ego_.step(f);
  ++counters_.frames;
  const TofMotion& m = last_;
  if (!m.has_previous) {
    if (counters_.frames > 1) ++counters_.gaps;
    return last_;
  }
  ++counters_.registrations;
  const double dt = m.dt_s();
  if (m.valid()) {
    integrate_camera(m.planar);
    camera_3d_ = camera_3d_ * m.base_delta;
    last_valid_rate_ = {m.planar.dx_m / dt, m.planar.dy_m / dt, m.planar.dyaw_rad / dt};
    have_rate_ = true;
    if (p_.use_camera) {
      // The method's choice: the registration's RMS error sets the observation covariance.
      const vision::RigidRegistration& r = m.registration;
      const double st = std::max(p_.camera_sigma_floor_m, r.rms_m / std::sqrt(std::max(1, r.inliers)) * p_.camera_sigma_gain);
      const double sv = st / dt, sw = st / std::max(r.spread_m, 0.1) / dt;
      const Eigen::Vector3d z(m.planar.dx_m / dt, m.planar.dy_m / dt, m.planar.dyaw_rad / dt);
      const Eigen::Matrix3d R = Eigen::Vector3d(sv * sv, sv * sv, sw * sw).asDiagonal();
      bring_filter_to(f.timestamp_ns);
      if (ekf_.observe_velocity(z, R) >= 0) ++counters_.fused; else ++counters_.gated;
    }
  } else {
    ++counters_.invalid_registrations;
    if (have_rate_) integrate_camera({last_valid_rate_.dx_m * dt, last_valid_rate_.dy_m * dt, last_valid_rate_.dyaw_rad * dt});
  }
  return last_;
}

PlanarPose TofOdometry::fused_pose() const {
  const auto& x = ekf_.state();
  return {x(filters::PlanarVelocityEkf::Px), x(filters::PlanarVelocityEkf::Py), x(filters::PlanarVelocityEkf::Yaw)};
}

Eigen::Matrix3d TofOdometry::fused_covariance_xy_yaw() const {
  const auto& P = ekf_.covariance();
  Eigen::Matrix3d c;
  const int idx[3] = {filters::PlanarVelocityEkf::Px, filters::PlanarVelocityEkf::Py, filters::PlanarVelocityEkf::Yaw};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c(i, j) = P(idx[i], idx[j]);
  return c;
}

}  // namespace robot::tof
