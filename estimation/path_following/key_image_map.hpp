#pragma once
// The taught route: a chain of key images, each with the relative pose to the previous one, and
// per pair of neighbours (a segment) the points both see, with their pixel positions in the two
// key images and their 3D position reconstructed between them. Translations are in map units:
// the first segment's baseline is 1, later segments are scaled to agree with the points they
// share with the one before (the monocular scale is unknown; `metres_per_unit` records it where
// the teach run had odometry, 0 otherwise).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimation/path_following/pinhole_camera.hpp"

namespace robot::path_following {

struct KeyImage {
  std::int64_t frame_index = 0;      // in the teach sequence
  std::int64_t timestamp_ns = 0;
  std::string image_file;           // PNG, relative to the map directory
  std::vector<std::uint8_t> grey;   // width x height, 8-bit
  // This key image's camera in the previous key image's frame: X_prev = R X_this + t (identity
  // for the first).
  Eigen::Matrix3d R_prev = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_prev = Eigen::Vector3d::Zero();
  double odometry_distance_m = 0;   // along the taught path where odometry was available, else 0
  // In simulation, where the teach run's base truly was (evaluation only, never used to steer).
  bool has_true_pose = false;
  double true_x_m = 0, true_y_m = 0, true_yaw_rad = 0;
};

struct SegmentPoint {
  Eigen::Vector2f a = Eigen::Vector2f::Zero(), b = Eigen::Vector2f::Zero();  // pixels in key images i, i + 1
  Eigen::Vector3f X = Eigen::Vector3f::Zero();  // key image i's camera frame, map units
};

struct Segment {
  std::string points_file;          // relative to the map directory
  std::vector<SegmentPoint> points;
  double reprojection_rms_px = 0;
  // The robot turned on the spot between the two key images (no parallax): the points are
  // bearings placed far away, and progress along the segment is the rotation made.
  bool rotation_only = false;
  // Centroid of the points' x in key i minus that in key i + 1 (pixels): the turn the route makes
  // over this segment, the feed-forward term of the steering law.
  double centroid_shift_px() const;
};

struct KeyImageMap {
  int version = 1;
  PinholeCamera camera;
  double metres_per_unit = 0;
  std::vector<KeyImage> keys;
  std::vector<Segment> segments;   // keys.size() - 1 of them
  // In simulation, the teach run's true path (x, y every ~0.1 m): what the repeat's lateral
  // error is measured against (evaluation only).
  std::vector<Eigen::Vector2d> true_path;

  // Key image k's camera in key image j's frame (X_j = R X_k + t), j <= k or j > k.
  Eigen::Isometry3d relative(int j, int k) const;
  // Key image k's camera in the first key image's frame.
  Eigen::Isometry3d pose_in_first(int k) const { return relative(0, k); }
  std::size_t bytes() const;        // memory of the images and the points
};

}  // namespace robot::path_following
