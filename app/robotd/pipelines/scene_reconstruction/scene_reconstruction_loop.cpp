#include "app/robotd/pipelines/scene_reconstruction/scene_reconstruction_loop.hpp"

#include "app/robotd/frame_copy.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace robot::app {

namespace {
Eigen::Isometry3d planar(const control::Pose2d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0);
  T.linear() = Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}
}  // namespace

SceneReconstructionLoop::SceneReconstructionLoop(hal::CameraDevice& camera, const render::CameraIntrinsics& k,
                                                 const Eigen::Isometry3d& base_to_optical, const SceneLoopParams& p,
                                                 WheelFeedQueue& wheels, hal::Mailbox<ObstacleReport>& out)
    : camera_(camera), p_(p), wheels_(wheels), out_(out) {
  rec_.configure(p.reconstruction, k, base_to_optical);
  map_.configure(p.grid);
  map_link_.configure(p.reconstruction.pool_capacity);
  odometry_.configure(p.odometry);
  odometry_.reset(p.start);
  cloud_.assign(std::max<std::size_t>(1, p.cloud_capacity), CloudPoint{});
}

bool SceneReconstructionLoop::base_pose_at(std::int64_t t, Eigen::Isometry3d& T) const {
  if (ring_n_ == 0) return false;
  // Newest first: the two readings around t (a frame newer than every reading takes the newest).
  const std::size_t cap = ring_.size();
  const Stamped* newer = &ring_[ring_head_];
  if (t >= newer->t) {
    T = planar(newer->pose);
    return true;
  }
  for (std::size_t i = 1; i < ring_n_; ++i) {
    const Stamped& older = ring_[(ring_head_ + cap - i) % cap];
    if (older.t <= t) {
      const double f = static_cast<double>(t - older.t) / static_cast<double>(std::max<std::int64_t>(1, newer->t - older.t));
      control::Pose2d p;
      p.x_m = older.pose.x_m + f * (newer->pose.x_m - older.pose.x_m);
      p.y_m = older.pose.y_m + f * (newer->pose.y_m - older.pose.y_m);
      p.yaw_rad = older.pose.yaw_rad + f * std::remainder(newer->pose.yaw_rad - older.pose.yaw_rad, 2 * M_PI);
      T = planar(p);
      return true;
    }
    newer = &older;
  }
  return false;  // older than the ring: the frame is too late to place
}

void SceneReconstructionLoop::step(hal::timestamp_ns) noexcept {
  hal::WheelState w;
  while (wheels_.try_pop(w)) {
    const double dt = last_wheel_ns_ < 0 ? 0.0 : 1e-9 * static_cast<double>(w.timestamp_ns - last_wheel_ns_);
    last_wheel_ns_ = w.timestamp_ns;
    const control::OdometryEstimate& e = odometry_.update(w.position_rad[hal::kLeft], w.position_rad[hal::kRight], dt);
    ring_head_ = (ring_head_ + 1) % ring_.size();
    ring_[ring_head_] = {w.timestamp_ns, e.pose};
    if (ring_n_ < ring_.size()) ++ring_n_;
  }
  hal::ImagePool::Lease lease;
  while (camera_.read(lease) == hal::Status::Ok) {
    const hal::ImageFrame& f = lease.meta();
    ++frames_;
    if (record_) copy_frame_into(*record_, lease);
    Eigen::Isometry3d T_base;
    if (f.image.format != hal::PixelFormat::Mono8 || !base_pose_at(f.timestamp_ns, T_base)) {
      ++no_odometry_;
      continue;
    }
    last_base_ = T_base;
    const scene::FrameResult r = rec_.step({f.timestamp_ns, f.image.data, f.image.stride_bytes, T_base});
    // The map is in odom (where the robot's pose is); the features in the reconstruction's frame.
    if (p_.map_follows_estimates) map_link_.update(rec_.features(), rec_.newly_converged(), map_, r.T_odom_world);
    for (std::int32_t idx : rec_.newly_converged()) {
      const scene::SceneFeature& feat = rec_.features()[static_cast<std::size_t>(idx)];
      const Eigen::Vector3d x = r.T_odom_world * feat.ekf.position();
      if (!p_.map_follows_estimates) map_.add_point(x);
      ++map_points_;
      int grey = 0;
      for (std::uint8_t v : feat.patch) grey += v;
      cloud_[cloud_head_] = {static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z()),
                             static_cast<float>(grey) / static_cast<float>(feat.patch.size())};
      cloud_head_ = (cloud_head_ + 1) % cloud_.size();
      cloud_n_ = std::min(cloud_n_ + 1, cloud_.size());
    }
    tracked_sum_ += r.tracked;
    if (!r.healthy) ++unhealthy_;
    ObstacleReport o;
    o.timestamp_ns = f.timestamp_ns;
    o.nearest = map_.nearest_in_corridor(T_base, p_.corridor_half_width_m, p_.look_ahead_m);
    o.frames = frames_;
    o.map_points = map_points_;
    o.tracked = r.tracked;
    o.healthy = r.healthy;
    o.mean_tracked = tracked_sum_ / static_cast<double>(frames_);
    o.unhealthy_frames = unhealthy_;
    o.heading_correction_rad = -std::atan2(r.T_odom_world.linear()(1, 0), r.T_odom_world.linear()(0, 0));
    out_.publish(o);
    if (map_feed_ && (last_map_ns_ < 0 || f.timestamp_ns - last_map_ns_ >= map_interval_ns_)) publish_map(f.timestamp_ns);
    if (cloud_feed_ && (last_cloud_ns_ < 0 || f.timestamp_ns - last_cloud_ns_ >= cloud_interval_ns_)) publish_cloud(f.timestamp_ns);
    if (feed_) {
      control::ObstacleAhead a;
      a.timestamp_ns = f.timestamp_ns;
      a.healthy = r.healthy;
      a.found = o.nearest.found;
      // The cell's near edge, from the front of the footprint.
      a.clearance_m = o.nearest.distance_m - footprint_radius_m_ - 0.5 * p_.grid.resolution_m;
      feed_->publish(a);
    }
  }
}

void SceneReconstructionLoop::publish_map(std::int64_t t) noexcept {
  hal::ImagePool::Lease slot = map_feed_->acquire_for_write();
  if (!slot.valid()) return;  // the recorder has not taken the last ones: it gets the next
  last_map_ns_ = t;
  const scene::ObstacleGridParams& g = map_.params();
  auto* px = reinterpret_cast<std::int8_t*>(slot.bytes());
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col)
      px[row * g.cols + col] = map_.is_obstacle(col, row) ? 100 : map_.is_seen(col, row) ? 0 : -1;
  hal::ImageFrame& m = slot.meta();
  m.timestamp_ns = t;
  m.sequence = static_cast<std::uint32_t>(frames_);
  m.image = {slot.bytes(), g.cols, g.rows, g.cols, hal::PixelFormat::Mono8};
  slot.commit();
}

void SceneReconstructionLoop::publish_cloud(std::int64_t t) noexcept {
  if (cloud_n_ == 0) return;  // nothing converged yet: no message
  hal::ImagePool::Lease slot = cloud_feed_->acquire_for_write();
  if (!slot.valid()) return;  // the recorder has not taken the last ones: it gets the next
  last_cloud_ns_ = t;
  // Oldest first: from the ring's tail to its head. A slot smaller than the ring takes the newest.
  const std::size_t n = std::min(cloud_n_, slot.size_bytes() / sizeof(CloudPoint));
  const std::size_t first = (cloud_head_ + cloud_.size() - n) % cloud_.size();
  const std::size_t run = std::min(n, cloud_.size() - first);
  std::memcpy(slot.bytes(), cloud_.data() + first, run * sizeof(CloudPoint));
  std::memcpy(slot.bytes() + run * sizeof(CloudPoint), cloud_.data(), (n - run) * sizeof(CloudPoint));
  hal::ImageFrame& m = slot.meta();
  m.timestamp_ns = t;
  m.sequence = static_cast<std::uint32_t>(frames_);
  m.image = {slot.bytes(), static_cast<int>(n), 1, static_cast<int>(n * sizeof(CloudPoint)), hal::PixelFormat::Float32};
  slot.commit();
}

}  // namespace robot::app
