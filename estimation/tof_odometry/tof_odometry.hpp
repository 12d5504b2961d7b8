#pragma once
// The ToF odometry of the robot: frame-to-frame ToF ego-motion, integrated on its own
// ("camera only", as in the method's baseline) and fused with the IMU (and the wheels) in the
// planar EKF, whose camera observation covariance comes from the registration's RMS residual.
// A registration marked invalid is never fused: the filter carries on on the IMU and wheels, and
// the camera-only track on its last valid velocity. Allocation-free after configure().
//
// The camera enters twice. Each frame's motion from the previous frame is a velocity observation
// (as in the method). But the frames are registered against a keyframe, so consecutive motions are
// differences of keyframe registrations and their errors do not add up within a keyframe span: as
// velocities alone the filter would take them as independent and weigh the camera down by the
// number of frames in a span (measured on tof_square: 0.11 deg of yaw error per span of about 12
// frames, where independent per-frame errors would give 0.4 deg). So when a span ends (the frame
// becomes the next keyframe), and every keyframe_reobserve_s while it lasts (the robot standing
// still), the motion since the keyframe is also observed against the filter's pose cloned at the
// keyframe (stochastic cloning). The wheels' systematic errors are the filter's (see
// planar_velocity_ekf.hpp); what those states leave over is in the wheels' sigmas below.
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
  // What the filter's wheel error states leave over, as a sigma proportional to the speed (the
  // mean wheel radius error, which only a speed reference reveals) and to the yaw rate (a skid that
  // grows with the turn rate, which one yaw-scale state follows only in part), added to the above.
  double wheel_speed_sigma_fraction = 0.01, wheel_yaw_rate_sigma_fraction = 0.05;
  // Camera observation: translation sigma = rms / sqrt(inliers) * gain (at least floor_m), yaw sigma
  // the same over the inliers' spread. (Gain 2: measured per-frame errors on tof_square are 1.1 to
  // 2.3 times rms / sqrt(inliers).)
  double camera_sigma_gain = 2.0, camera_sigma_floor_m = 0.0005;
  // A differential-drive base does not slide sideways: vy = 0 with this sigma at every ToF frame
  // when the wheels (which carry the same constraint) are not used.
  double nonholonomic_sigma_mps = 0.02;
  // Keyframe-relative observation (see above): translation sigma rms / sqrt(inliers) *
  // keyframe_sigma_gain (at least camera_sigma_floor_m), yaw sigma rms / sqrt(inliers) *
  // keyframe_yaw_sigma_gain over the inliers' spread. Measured on tof_square seeds 1-3 (235 spans):
  // the translation errors are 1.3 to 2.0 times rms / sqrt(inliers) and partly a bias that grows
  // with the baseline, hence gain 4; the yaw errors 0.27 to 0.30 times rms / sqrt(inliers) / spread,
  // hence 0.35. (Gains chosen among 1.2 / 1.7 / 2.5 / 3 / 4 / 6 / 8 and 0.25 / 0.3 / 0.35 / 0.45 /
  // 0.5 / 0.7 on seeds 1-3.) Observing a long span more than once counts its keyframe's own error
  // more than once; at standstill that pins the pose to the keyframe, which is what it should do.
  bool keyframe_fusion = true;
  double keyframe_sigma_gain = 4.0, keyframe_yaw_sigma_gain = 0.35;
  double keyframe_reobserve_s = 2.0;
};

struct TofOdometryCounters {
  std::uint64_t frames = 0, registrations = 0, invalid_registrations = 0, gaps = 0, fused = 0, gated = 0;
  std::uint64_t imu_samples = 0, wheel_updates = 0;
  std::uint64_t keyframe_updates = 0, keyframe_gated = 0;  // keyframe-relative observations
  std::uint64_t late_registrations = 0;  // applied after the filter had passed their frame's time
};

class TofOdometry {
 public:
  void configure(const TofOdometryParams& p);
  void reset(const PlanarPose& start, std::int64_t t_ns);
  void on_imu(const hal::ImuSample& s) noexcept;
  // The IMU sample that will end the interval the next observations fall in, when the caller
  // already has it: an MTi-class sample is the mean over the interval up to its stamp, so the
  // filter is brought to an observation inside that interval at this sample's rate, not at the
  // previous one's (on real threads the wheels and the camera land between IMU samples, and in a
  // turn the previous rate is the wrong one for a whole interval each time).
  void next_imu(const hal::ImuSample& s) noexcept;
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
  // The sample's rate of turn and acceleration in base_link, at base_link's origin; false if not finite.
  bool imu_in_base(const hal::ImuSample& s, double& gz, double& ax, double& ay) const noexcept;
  void integrate_camera(const PlanarDelta& d) noexcept;
  void observe_keyframe_motion(const PlanarMotion& m) noexcept;
  void start_keyframe(std::int64_t t_ns) noexcept;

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
  double next_gz_ = 0, next_ax_ = 0, next_ay_ = 0;  // next_imu()'s sample, until on_imu takes it
  std::int64_t next_imu_ns_ = -1;
  bool have_imu_ = false;
  hal::WheelState last_wheels_{};
  bool have_wheels_ = false;
  std::int64_t clone_ns_ = -1;         // the keyframe the filter's pose clone belongs to (-1: none)
  std::int64_t keyframe_observed_ns_ = 0;  // when the motion since it was last observed
  TofOdometryCounters counters_;
};

}  // namespace robot::tof
