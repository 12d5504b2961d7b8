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
  clone_ns_ = -1;
  keyframe_observed_ns_ = t_ns;
  last_imu_ns_ = -1;
  next_imu_ns_ = -1;
  counters_ = {};
  last_ = {};
}

void TofOdometry::bring_filter_to(std::int64_t t_ns) noexcept {
  if (t_ns <= ekf_.time_ns()) return;
  // The sample whose interval holds t if the caller gave it, else a zero-order hold of the last.
  if (next_imu_ns_ >= t_ns) {
    ekf_.predict(next_gz_, next_ax_, next_ay_, t_ns);
  } else if (have_imu_) {
    ekf_.predict(gz_, ax_, ay_, t_ns);
  }
}

bool TofOdometry::imu_in_base(const hal::ImuSample& s, double& gz, double& ax, double& ay) const noexcept {
  const Eigen::Matrix3d& R = p_.base_to_imu.linear();
  const Eigen::Vector3d w = R * Eigen::Vector3d(s.rate_of_turn_radps[0], s.rate_of_turn_radps[1], s.rate_of_turn_radps[2]);
  Eigen::Vector3d a = R * Eigen::Vector3d(s.acceleration_mps2[0], s.acceleration_mps2[1], s.acceleration_mps2[2]);
  if (!w.allFinite() || !a.allFinite()) return false;
  // The accelerometer sits at r from base_link: remove the tangential (alpha x r) and centripetal
  // (w x (w x r)) terms, which while the robot turns are as large as its own acceleration.
  const Eigen::Vector3d r = p_.base_to_imu.translation();
  const double dt = last_imu_ns_ >= 0 ? static_cast<double>(s.timestamp_ns - last_imu_ns_) * 1e-9 : 0.0;
  const double alpha = have_imu_ && dt > 1e-4 && dt < 0.1 ? (w.z() - gz_) / dt : 0.0;
  a.x() += alpha * r.y() + w.z() * w.z() * r.x();
  a.y() += -alpha * r.x() + w.z() * w.z() * r.y();
  gz = w.z();
  ax = a.x();
  ay = a.y();
  return true;
}

void TofOdometry::next_imu(const hal::ImuSample& s) noexcept {
  if (s.timestamp_ns > ekf_.time_ns() && imu_in_base(s, next_gz_, next_ax_, next_ay_)) next_imu_ns_ = s.timestamp_ns;
}

void TofOdometry::on_imu(const hal::ImuSample& s) noexcept {
  next_imu_ns_ = -1;
  double gz, ax, ay;
  if (!imu_in_base(s, gz, ax, ay)) return;
  last_imu_ns_ = s.timestamp_ns;
  // An MTi-class sample is the mean over the interval that ends at its stamp: integrate it over
  // that interval (from the filter's time, which the previous sample or an observation left there).
  gz_ = gz;
  ax_ = ax;
  ay_ = ay;
  if (s.timestamp_ns > ekf_.time_ns()) ekf_.predict(gz_, ax_, ay_, s.timestamp_ns);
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
      const double sv = std::hypot(p_.wheel_sigma_mps, p_.wheel_speed_sigma_fraction * v);
      const double sw = std::hypot(p_.wheel_sigma_radps, p_.wheel_yaw_rate_sigma_fraction * om);
      if (ekf_.observe_wheels(v, om, sv, sw) >= 0) ++counters_.wheel_updates;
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
  on_motion(summarize(last_));
  return last_;
}

void TofOdometry::on_motion(const PlanarMotion& motion) noexcept {
  last_planar_ = motion;
  ++counters_.frames;
  const PlanarMotion& m = last_planar_;
  if (!m.has_previous) {
    if (counters_.frames > 1) ++counters_.gaps;
    if (m.becomes_keyframe) start_keyframe(m.timestamp_ns);
    return;
  }
  ++counters_.registrations;
  if (m.timestamp_ns < ekf_.time_ns()) ++counters_.late_registrations;
  const double dt = m.dt_s();
  if (m.valid) {
    integrate_camera(m.planar);
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.translation() = Eigen::Vector3d(m.translation[0], m.translation[1], m.translation[2]);
    delta.linear() = Eigen::Quaterniond(m.rotation_xyzw[3], m.rotation_xyzw[0], m.rotation_xyzw[1], m.rotation_xyzw[2]).toRotationMatrix();
    camera_3d_ = camera_3d_ * delta;
    last_valid_rate_ = {m.planar.dx_m / dt, m.planar.dy_m / dt, m.planar.dyaw_rad / dt};
    have_rate_ = true;
    if (p_.use_camera) {
      // The method's choice: the registration's RMS error sets the observation covariance.
      const double st = std::max(p_.camera_sigma_floor_m, m.rms_m / std::sqrt(std::max(1, m.inliers)) * p_.camera_sigma_gain);
      const double sv = st / dt, sw = st / std::max(m.spread_m, 0.1) / dt;
      const Eigen::Vector3d z(m.planar.dx_m / dt, m.planar.dy_m / dt, m.planar.dyaw_rad / dt);
      const Eigen::Matrix3d R = Eigen::Vector3d(sv * sv, sv * sv, sw * sw).asDiagonal();
      bring_filter_to(m.timestamp_ns);
      if (!p_.use_wheels) ekf_.observe_lateral(p_.nonholonomic_sigma_mps);
      const double nis = ekf_.observe_velocity(z, R);
      if (nis >= 0) ++counters_.fused; else ++counters_.gated;
      observe_keyframe_motion(m);
    }
    if (m.becomes_keyframe) start_keyframe(m.timestamp_ns);
  } else {
    if (m.becomes_keyframe) start_keyframe(m.timestamp_ns);  // registration failed: the ego-motion starts over here
    ++counters_.invalid_registrations;
    if (have_rate_) integrate_camera({last_valid_rate_.dx_m * dt, last_valid_rate_.dy_m * dt, last_valid_rate_.dyaw_rad * dt});
  }
}

void TofOdometry::observe_keyframe_motion(const PlanarMotion& m) noexcept {
  if (!p_.keyframe_fusion || m.keyframe_ns != clone_ns_) return;  // no clone of that keyframe (reset, gap)
  const bool due = m.becomes_keyframe ||
                   static_cast<double>(m.timestamp_ns - keyframe_observed_ns_) * 1e-9 >= p_.keyframe_reobserve_s;
  if (!due) return;
  keyframe_observed_ns_ = m.timestamp_ns;
  const double e = m.rms_m / std::sqrt(std::max(1, m.inliers));
  const double st = std::max(p_.camera_sigma_floor_m, e * p_.keyframe_sigma_gain);
  const double sy = e * p_.keyframe_yaw_sigma_gain / std::max(m.spread_m, 0.1);
  const Eigen::Vector3d z(m.keyframe_delta.dx_m, m.keyframe_delta.dy_m, m.keyframe_delta.dyaw_rad);
  const Eigen::Matrix3d R = Eigen::Vector3d(st * st, st * st, sy * sy).asDiagonal();
  if (ekf_.observe_relative_pose(z, R) >= 0) ++counters_.keyframe_updates; else ++counters_.keyframe_gated;
}

void TofOdometry::start_keyframe(std::int64_t t_ns) noexcept {
  if (!p_.use_camera || !p_.keyframe_fusion) return;
  bring_filter_to(t_ns);
  ekf_.clone_pose();
  clone_ns_ = t_ns;
  keyframe_observed_ns_ = t_ns;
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
