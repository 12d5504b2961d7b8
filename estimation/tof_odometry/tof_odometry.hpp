#pragma once
// The ToF odometry of the robot: frame-to-frame ToF ego-motion, integrated on its own
// ("camera only", as in the method's baseline) and fused with the IMU (and the wheels) in the
// planar EKF, whose camera observation covariance comes from the registration's RMS residual.
// A registration marked invalid is never fused: the filter carries on on the IMU and wheels, and
// the camera-only track on its last valid velocity. Allocation-free after configure().
#include <cstdint>

#include <Eigen/Geometry>

#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/tof_frame.hpp"
#include "drivers/hal/wheel_state.hpp"
#include "estimation/filters/planar_velocity_ekf.hpp"
#include "estimation/tof_odometry/tof_ego_motion.hpp"

namespace robot::tof {

struct PlanarPose {
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

struct TofOdometryParams {
  TofIntrinsics intrinsics;
  Eigen::Isometry3d base_to_optical = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_to_imu = Eigen::Isometry3d::Identity();  // imu_link in base_link (calibration)
  TofEgoMotionParams ego;
  filters::PlanarEkfParams ekf;
  bool use_camera = true;
  bool use_wheels = true;
  double wheel_radius_m = 0.1, wheel_separation_m = 0.45;
  double wheel_sigma_mps = 0.005, wheel_sigma_radps = 0.01;
  // Camera observation: translation sigma = rms / sqrt(inliers) * gain (at least floor_m), yaw sigma
  // the same over the inliers' spread. (Gain 2: measured per-frame errors on tof_square are 1.1 to
  // 2.3 times rms / sqrt(inliers).)
  double camera_sigma_gain = 2.0, camera_sigma_floor_m = 0.0005;
  // A differential-drive base does not slide sideways: vy = 0 with this sigma at every ToF frame
  // when the wheels (which carry the same constraint) are not used.
  double nonholonomic_sigma_mps = 0.02;
};

struct TofOdometryCounters {
  std::uint64_t frames = 0, registrations = 0, invalid_registrations = 0, gaps = 0, fused = 0, gated = 0;
  std::uint64_t imu_samples = 0, wheel_updates = 0;
};

class TofOdometry {
 public:
  void configure(const TofOdometryParams& p);
  void reset(const PlanarPose& start, std::int64_t t_ns);
  void on_imu(const hal::ImuSample& s) noexcept;
  void on_wheels(const hal::WheelState& w) noexcept;
  const TofMotion& on_tof(const hal::TofFrame& f) noexcept;
  // A motion computed elsewhere (another TofOdometry's last_motion()): lets several filter
  // configurations share one ego-motion run.
  void on_motion(const PlanarMotion& m) noexcept;

  PlanarPose camera_only_pose() const { return camera_; }
  const Eigen::Isometry3d& camera_only_pose_3d() const { return camera_3d_; }  // base_link(start) <- base_link(now)
  PlanarPose fused_pose() const;
  Eigen::Matrix3d fused_covariance_xy_yaw() const;
  const filters::PlanarVelocityEkf& filter() const { return ekf_; }
  const TofOdometryCounters& counters() const { return counters_; }
  const TofMotion& last_motion() const { return last_; }
  const PlanarMotion& last_planar_motion() const { return last_planar_; }

 private:
  void bring_filter_to(std::int64_t t_ns) noexcept;
  void integrate_camera(const PlanarDelta& d) noexcept;

  TofOdometryParams p_;
  TofEgoMotion ego_;
  filters::PlanarVelocityEkf ekf_;
  TofMotion last_;
  PlanarMotion last_planar_;
  PlanarPose camera_;
  Eigen::Isometry3d camera_3d_ = Eigen::Isometry3d::Identity();
  PlanarDelta last_valid_rate_;  // per second
  bool have_rate_ = false;
  double gz_ = 0, ax_ = 0, ay_ = 0;  // last IMU sample in base_link, at base_link's origin
  std::int64_t last_imu_ns_ = -1;
  bool have_imu_ = false;
  hal::WheelState last_wheels_{};
  bool have_wheels_ = false;
  TofOdometryCounters counters_;
};

}  // namespace robot::tof
