#pragma once
// Teach: builds the key-image map online from the camera's frames. Harris points of the current
// key image are tracked into every frame with the differential tracker (always against their
// appearance in the key image); the relative pose between the key image and the frame is
// estimated in a robust loop (TeachParams::solver: the 5-point algorithm offline, the 8-point one
// in robotd) and the points are
// triangulated. A new key image is taken when too few points survive, when the points have grown
// by more than max_scale_change (the robot came close), or when the reconstruction error rises:
// the last frame before that becomes the key image, so every segment closes on a frame whose
// tracks were still good. The points surviving into the new key image carry their 3D position
// there, which fixes the new segment's scale to the previous one's.
#include <cstdint>
#include <vector>

#include "estimation/path_following/differential_tracker.hpp"
#include "estimation/path_following/harris_detector.hpp"
#include "estimation/path_following/image_pyramid.hpp"
#include "estimation/path_following/key_image_map.hpp"
#include "estimation/path_following/eight_point_pose.hpp"

namespace robot::path_following {

struct TeachParams {
  TrackerParams tracker;
  HarrisParams harris;
  RelativePoseParams pose;
  // The essential-matrix solver: the 8-point one here; the offline tool passes OpenCV's 5-point
  // (relative_pose.hpp).
  RelativePoseSolver solver = &estimate_relative_pose_8pt;
  int pyramid_levels = 3;
  double min_survival = 0.5;      // of the points the key image started with
  int min_points = 40;
  double max_scale_change = 1.4;  // median point scale relative to the key image
  double max_reprojection_px = 1.0;
  double min_parallax_px = 3.0;   // median displacement before the geometry is worth estimating
  int max_frames_between_keys = 0;  // 0: no limit
};

struct TeachStats {
  std::int64_t frames = 0;
  std::int64_t tracked_sum = 0;   // points tracked per frame, summed
  int failed_segments = 0;        // key images forced without a usable relative pose
};

class MapBuilder {
 public:
  void configure(const PinholeCamera& cam, const TeachParams& p);
  // One camera frame (width x height, 8-bit). odometry_distance_m: distance driven so far, if
  // known (0 otherwise); it goes into the key image's record, never into the geometry.
  void step(const std::uint8_t* grey, int stride, std::int64_t frame_index, std::int64_t timestamp_ns,
            double odometry_distance_m = 0);
  // Closes the last segment at the last frame seen.
  void finish();
  const KeyImageMap& map() const { return map_; }
  KeyImageMap& map() { return map_; }
  const TeachStats& stats() const { return stats_; }
  int tracked_points() const { return alive_now_; }

 private:
  struct Point {
    PatchTemplate templ;
    Eigen::Vector2f key_xy = Eigen::Vector2f::Zero();
    WarpState cur, last;           // this frame, the last frame processed before it
    bool alive = false, last_alive = false;
    float vx = 0, vy = 0, vs = 1;  // motion per frame (pixels, scale ratio): the next frame's guess
    bool has_prior = false;        // 3D position in the key image's frame from the previous segment
    bool has_prior_before = false; // has_prior when this key image was started (the ratio's input)
    Eigen::Vector3d prior_X = Eigen::Vector3d::Zero();
  };
  struct Frame {
    std::vector<std::uint8_t> grey;
    std::int64_t index = -1, timestamp_ns = 0;
    double odometry_m = 0;
  };
  void start_key(const Frame& f, const ImagePyramid& pyr, bool from_last);
  void close_segment(bool use_last);
  bool rotation_between(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, Eigen::Matrix3d& R) const;
  void track_frame();

  PinholeCamera cam_;
  TeachParams p_;
  DifferentialTracker tracker_;
  HarrisDetector harris_;
  ImagePyramid key_pyr_, cur_pyr_, prev_pyr_;
  std::vector<Point> points_;
  std::vector<HarrisCorner> existing_;
  Frame cur_, prev_, key_;
  int key_points_ = 0, alive_now_ = 0, frames_since_key_ = 0;
  bool keyed_this_frame_ = false;
  double last_baseline_units_ = 1.0;
  KeyImageMap map_;
  TeachStats stats_;
};

}  // namespace robot::path_following
