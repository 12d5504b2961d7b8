#include "app/robotd/pipelines/tof_odometry/odometry_fusion_loop.hpp"

#include <algorithm>
#include <climits>

namespace robot::app {

OdometryFusionLoop::OdometryFusionLoop(const tof::TofOdometryParams& p, const tof::PlanarPose& start, ImuQueue& imu,
                                       WheelFeedQueue& wheels, MotionQueue& motions, hal::Mailbox<FusedOdometry>& out,
                                       hal::timestamp_ns camera_wait_ns)
    : start_(start), imu_(imu), wheels_(wheels), motions_(motions), out_(out), camera_wait_ns_(camera_wait_ns) {
  odo_.configure(p);
}

void OdometryFusionLoop::step(hal::timestamp_ns now) noexcept {
  const std::size_t before = imu_pending_.n + motion_pending_.n;
  while (imu_pending_.n < kPending && imu_.try_pop(imu_pending_.items[imu_pending_.n])) {
    imu_seen_ns_ = imu_pending_.items[imu_pending_.n].timestamp_ns;
    ++imu_pending_.n;
  }
  while (wheel_pending_.n < kPending && wheels_.try_pop(wheel_pending_.items[wheel_pending_.n])) {
    wheels_seen_ns_ = wheel_pending_.items[wheel_pending_.n].timestamp_ns;
    ++wheel_pending_.n;
  }
  while (motion_pending_.n < kPending && motions_.try_pop(motion_pending_.items[motion_pending_.n])) {
    motion_seen_ns_ = std::max<std::int64_t>(motion_seen_ns_, motion_pending_.items[motion_pending_.n].timestamp_ns);
    ++motion_pending_.n;
  }
  const bool fresh = imu_pending_.n + motion_pending_.n > before;
  if (!started_) {
    odo_.reset(start_, now);
    started_ = true;
  }
  // Everything up to the time both regular streams have reached; a full buffer forces progress.
  std::int64_t safe = std::min(imu_seen_ns_, wheels_seen_ns_);
  if (wheels_seen_ns_ == INT64_MIN) safe = imu_seen_ns_;  // no wheel readings (yet): do not wait for them
  // Once the camera streams, up to its last frame, but never further than camera_wait behind now.
  if (motion_seen_ns_ != INT64_MIN) safe = std::min(safe, std::max<std::int64_t>(motion_seen_ns_, now - camera_wait_ns_));
  if (imu_pending_.n == kPending || wheel_pending_.n == kPending || motion_pending_.n == kPending) safe = INT64_MAX;
  std::size_t i = 0, w = 0, m = 0;
  for (;;) {
    const std::int64_t ti = i < imu_pending_.n ? imu_pending_.items[i].timestamp_ns : INT64_MAX;
    const std::int64_t tw = w < wheel_pending_.n ? wheel_pending_.items[w].timestamp_ns : INT64_MAX;
    const std::int64_t tm = m < motion_pending_.n ? motion_pending_.items[m].timestamp_ns : INT64_MAX;
    const std::int64_t t = std::min({ti, tw, tm});
    if (t == INT64_MAX || t > safe) break;
    if (ti == t) {
      odo_.on_imu(imu_pending_.items[i++]);
      continue;
    }
    if (i < imu_pending_.n) odo_.next_imu(imu_pending_.items[i]);  // the sample whose interval holds t
    if (tw == t) {
      odo_.on_wheels(wheel_pending_.items[w++]);
    } else {
      odo_.on_motion(motion_pending_.items[m++]);
    }
  }
  imu_pending_.drop_front(i);
  wheel_pending_.drop_front(w);
  motion_pending_.drop_front(m);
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
  f.counters = odo_.counters();
  f.initialised = true;
  out_.publish(f);
  if (feed_ && fresh) feed_->try_push(f);
}

}  // namespace robot::app
