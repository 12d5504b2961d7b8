#include "app/robotd/odometry_fusion_loop.hpp"

namespace robot::app {

OdometryFusionLoop::OdometryFusionLoop(const tof::TofOdometryParams& p, const tof::PlanarPose& start, ImuQueue& imu,
                                       FusionWheelQueue& wheels, MotionQueue& motions, hal::Mailbox<FusedOdometry>& out)
    : start_(start), imu_(imu), wheels_(wheels), motions_(motions), out_(out) {
  odo_.configure(p);
}

void OdometryFusionLoop::step(hal::timestamp_ns now) noexcept {
  std::size_t ni = 0, nw = 0, nm = 0;
  while (ni < kBatch && imu_.try_pop(imu_batch_[ni])) ++ni;
  while (nw < kBatch && wheels_.try_pop(wheel_batch_[nw])) ++nw;
  while (nm < kBatch && motions_.try_pop(motion_batch_[nm])) ++nm;
  if (!started_) {
    odo_.reset(start_, now);
    started_ = true;
  }
  // Each queue is in time order: a three-way merge. A motion can trail the IMU by a loop period
  // (its frame took that long); the filter then applies it at its own, slightly later, time.
  std::size_t i = 0, w = 0, m = 0;
  while (i < ni || w < nw || m < nm) {
    const std::int64_t ti = i < ni ? imu_batch_[i].timestamp_ns : INT64_MAX;
    const std::int64_t tw = w < nw ? wheel_batch_[w].timestamp_ns : INT64_MAX;
    const std::int64_t tm = m < nm ? motion_batch_[m].timestamp_ns : INT64_MAX;
    if (ti <= tw && ti <= tm) {
      odo_.on_imu(imu_batch_[i++]);
    } else if (tw <= tm) {
      odo_.on_wheels(wheel_batch_[w++]);
    } else {
      odo_.on_motion(motion_batch_[m++]);
    }
  }
  FusedOdometry f;
  f.timestamp_ns = odo_.filter().time_ns();
  const tof::PlanarPose p = odo_.fused_pose(), c = odo_.camera_only_pose();
  f.x_m = p.x_m;
  f.y_m = p.y_m;
  f.yaw_rad = p.yaw_rad;
  const auto& x = odo_.filter().state();
  f.vx_mps = x(filters::PlanarVelocityEkf::Vx);
  f.vy_mps = x(filters::PlanarVelocityEkf::Vy);
  f.omega_radps = x(filters::PlanarVelocityEkf::Omega);
  const Eigen::Matrix3d cov = odo_.fused_covariance_xy_yaw();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) f.cov_xy_yaw[r * 3 + k] = cov(r, k);
  f.camera_x_m = c.x_m;
  f.camera_y_m = c.y_m;
  f.camera_yaw_rad = c.yaw_rad;
  const tof::TofOdometryCounters& k = odo_.counters();
  f.frames = k.frames;
  f.registrations = k.registrations;
  f.invalid_registrations = k.invalid_registrations;
  f.gaps = k.gaps;
  f.fused = k.fused;
  f.gated = k.gated;
  f.initialised = true;
  out_.publish(f);
  if (feed_ && (ni > 0 || nm > 0)) feed_->try_push(f);
}

}  // namespace robot::app
