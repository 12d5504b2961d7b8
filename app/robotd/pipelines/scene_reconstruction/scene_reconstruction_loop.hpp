#pragma once
// The scene reconstruction loop: the mono camera's reader. Wheel readings are integrated into an
// odometry of its own (the nominal geometry, as the control loop's) kept in a short ring, so that
// each frame gets the base pose at its own timestamp; the frame then goes through the
// reconstruction, its converged points into the obstacle map (odom frame), and the nearest obstacle
// in the driving corridor into a mailbox (for the safety supervisor). Frame-driven: polled at twice
// the frame rate. Everything is allocated in the constructor; step() never allocates.
#include <array>
#include <cstdint>
#include <vector>

#include "app/robotd/loop_messages.hpp"
#include "app/runtime/loop_body.hpp"
#include "control/obstacle_guard.hpp"
#include "control/wheel_odometry.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/mailbox.hpp"
#include "estimation/scene_reconstruction/feature_map_link.hpp"
#include "estimation/scene_reconstruction/obstacle_grid.hpp"
#include "estimation/scene_reconstruction/scene_reconstructor.hpp"

namespace robot::app {

struct ObstacleReport {
  std::int64_t timestamp_ns = 0;
  scene::NearestObstacle nearest;
  std::uint64_t frames = 0, map_points = 0;
  int tracked = 0;
  double mean_tracked = 0;
  std::uint64_t unhealthy_frames = 0;
  bool healthy = false;
  // The images' correction of the odometry's heading so far (the reconstruction's frame in odom):
  // how far the wheel odometry's yaw has drifted since the start, as the camera sees it.
  double heading_correction_rad = 0;
};

// A point of the recorded cloud (/scene_reconstruction/points): a converged feature's position in
// the odom frame and its grey level (the mean of its window), as PointCloud2 x, y, z, intensity.
struct CloudPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
};
static_assert(sizeof(CloudPoint) == 16, "PointCloud2 point_step is 16");

struct SceneLoopParams {
  scene::ReconstructionParams reconstruction;
  scene::ObstacleGridParams grid;
  control::WheelOdometryParams odometry;
  control::Pose2d start;
  double corridor_half_width_m = 0.35;
  double look_ahead_m = 4.0;
  std::size_t cloud_capacity = 4096;  // the recorded cloud: the newest this many converged points
  // The map follows the features' refined estimates (FeatureMapLink); false: a feature is mapped
  // once, where it was when it converged.
  bool map_follows_estimates = true;
};

class SceneReconstructionLoop final : public runtime::LoopBody {
 public:
  SceneReconstructionLoop(hal::CameraDevice& camera, const render::CameraIntrinsics& k, const Eigen::Isometry3d& base_to_optical,
                          const SceneLoopParams& p, WheelFeedQueue& wheels, hal::Mailbox<ObstacleReport>& out);
  void step(hal::timestamp_ns now) noexcept override;

  // Start-up: also feed the safety supervisor's obstacle stop (clearance from the footprint's front).
  void set_obstacle_feed(hal::Mailbox<control::ObstacleAhead>* feed, double footprint_radius_m) {
    feed_ = feed;
    footprint_radius_m_ = footprint_radius_m;
  }
  // Start-up, when recording: a copy of every frame read goes here (the recorder's source).
  void set_recording_pool(hal::ImagePool* pool) { record_ = pool; }
  // Start-up, when recording or serving the live view: once per map_interval_ns of frame time, the
  // obstacle map as occupancy bytes (one per cell, row-major from min_x/min_y: -1 unseen, 0 free,
  // 100 obstacle) into a pool of cols x rows byte images.
  void set_map_feed(hal::ImagePool* pool, std::int64_t map_interval_ns) {
    map_feed_ = pool;
    map_interval_ns_ = map_interval_ns;
  }
  // Start-up, when recording or serving the live view: once per cloud_interval_ns of frame time, the
  // newest cloud_capacity converged points (oldest first) as CloudPoints into a pool whose slots
  // hold cloud_capacity of them (the frame's width = the number of points).
  void set_cloud_feed(hal::ImagePool* pool, std::int64_t cloud_interval_ns) {
    cloud_feed_ = pool;
    cloud_interval_ns_ = cloud_interval_ns;
  }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t frames_without_odometry() const { return no_odometry_; }
  const scene::ObstacleGrid& map() const { return map_; }
  const scene::FeatureMapLink& map_link() const { return map_link_; }

 private:
  bool base_pose_at(std::int64_t t, Eigen::Isometry3d& T) const;

  hal::CameraDevice& camera_;
  SceneLoopParams p_;
  WheelFeedQueue& wheels_;
  hal::Mailbox<ObstacleReport>& out_;
  scene::SceneReconstructor rec_;
  scene::ObstacleGrid map_;
  scene::FeatureMapLink map_link_;
  control::WheelOdometry odometry_;
  struct Stamped {
    std::int64_t t = 0;
    control::Pose2d pose;
  };
  std::array<Stamped, 128> ring_{};  // about a second of wheel readings at 100 Hz
  std::size_t ring_n_ = 0, ring_head_ = 0;
  std::int64_t last_wheel_ns_ = -1;
  std::uint64_t frames_ = 0, no_odometry_ = 0, map_points_ = 0, unhealthy_ = 0;
  double tracked_sum_ = 0;
  Eigen::Isometry3d last_base_ = Eigen::Isometry3d::Identity();
  hal::Mailbox<control::ObstacleAhead>* feed_ = nullptr;
  hal::ImagePool* record_ = nullptr;
  hal::ImagePool* map_feed_ = nullptr;
  std::int64_t map_interval_ns_ = 1'000'000'000, last_map_ns_ = -1;
  void publish_map(std::int64_t t) noexcept;
  void publish_cloud(std::int64_t t) noexcept;
  std::vector<CloudPoint> cloud_;  // ring of the newest converged points (capacity from the params)
  std::size_t cloud_n_ = 0, cloud_head_ = 0;  // head: where the next point goes
  hal::ImagePool* cloud_feed_ = nullptr;
  std::int64_t cloud_interval_ns_ = 500'000'000, last_cloud_ns_ = -1;
  double footprint_radius_m_ = 0.3;
};

}  // namespace robot::app
