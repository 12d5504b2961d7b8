#pragma once
// Repeat: localisation and tracking along the taught key-image map. The current image lies
// between key images i and i+1 (the segment); the segment's points, reconstructed between the two,
// are tracked with the differential tracker against their appearance in key image i, and the
// camera's pose relative to key image i is found from them (three-view geometry: key i, key i+1
// and the current image share these points; the pose is a robust Gauss-Newton resection on the
// segment's 3D points). Every point is then predicted by point transfer -- projected through the
// pose, with its scale from the depth ratio -- so a point lost behind a passing cart is sought
// again at once where it must be; a tracked point far from its transferred position is an
// outlier (a moving object, a false match) and is left out. The position along the segment
// (`progress`, 0 at key i, 1 at key i+1) switches the segment forwards or backwards.
// Initial localisation and re-localisation after most points are lost: SIFT against every key
// image, Lowe's ratio test at 0.6, the key image with the most matches wins.
// The steering quantities (the feature centroid now against the key images', and the taught
// turn as a feed-forward) are handed to control/image_based_steering.
// Everything is sized in configure(); step() allocates nothing.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimation/path_following/differential_tracker.hpp"
#include "estimation/path_following/image_pyramid.hpp"
#include "estimation/path_following/key_image_map.hpp"
#include "estimation/vision/descriptor_matcher.hpp"
#include "estimation/vision/sift_detector.hpp"

namespace robot::path_following {

struct RepeatParams {
  TrackerParams tracker;
  int pyramid_levels = 3;
  int max_points = 200;           // per segment (the strongest-spread first ones of the map)
  int min_inliers = 8;
  double min_inlier_fraction = 0.4;  // of the tracked points; below: tracking has degraded, re-localise
  double inlier_px = 3.0;         // reprojection residual of a consistent point
  double huber_px = 1.5;
  int pose_iterations = 15;
  int lost_frames_to_relocalise = 1;  // frames without a pose before the SIFT search
  int min_localisation_matches = 12;
  int few_features_for_stretch = 60;  // fewer SIFT features in a view: its contrast is stretched and it is searched again
  int stretched_relocalisation_window = 6;  // ... against this many key images either side only
  int relocalisation_window = 20;  // key images either side of the last tracked segment searched
  double max_jump_fraction = 0.5;   // of the segment length: a pose further from the prediction is degraded
  double backward_hysteresis = 0.25;  // progress below -this switches to the segment behind
  int backward_frames = 3;        // ... for this many frames in a row (one jittery pose is not a reverse)
  double sift_ratio = 0.6;
  int sift_features = 300;
  double goal_progress = 1.0;     // on the last segment: the goal
  double goal_variance_rise = 1.5;  // ... or the variance of the centroid differences rising by this
  int start_node = -1;            // >= 0: start between this key image and the next (no search)
};

enum class RepeatState : std::uint8_t { NotLocalised, Tracking, Lost, GoalReached };
const char* to_string(RepeatState s) noexcept;

struct RepeatOutput {
  RepeatState state = RepeatState::NotLocalised;
  bool localised = false;
  int prev_node = -1, next_node = -1;
  int tracked_points = 0;         // tracked by the differential tracker this frame
  int inliers = 0;                // of those, consistent with the pose
  double progress = 0;            // along the segment, 0 at prev_node, 1 at next_node
  double reprojection_rms_px = 0;
  // Steering inputs (control/image_based_steering.hpp): the inliers' mean x now minus the mean of
  // their x in the two key images weighted by the progress (pixels); the taught turn over this
  // segment (rad, + left) at the rate the robot progresses along it (rad per frame); the larger
  // |turn| of this segment and the next; +1 / -1 where this segment is a turn on the spot.
  double centroid_error_px = 0;
  double turn_per_frame_rad = 0, turn_ahead_rad = 0;
  int turn_on_spot = 0;
  double speed_units_per_frame = 0;  // along the route, map units (smoothed)
  // The camera's offset to the right of the segment's line, over the look-ahead distance (two
  // mean segment lengths): the pose from the three-view geometry, in the map's own units.
  double lateral_over_lookahead = 0;
  double centroid_variance_px2 = 0;
  bool relocalised = false;       // the SIFT search ran this frame
  bool switched = false;
  Eigen::Isometry3d camera_from_prev = Eigen::Isometry3d::Identity();  // X_cur = T X_prev_node, map units
};

class RouteFollower {
 public:
  void configure(const KeyImageMap& map, const RepeatParams& p);
  void reset();
  const RepeatOutput& step(const std::uint8_t* grey, int stride) noexcept;
  const RepeatOutput& output() const { return out_; }
  const KeyImageMap& map() const { return *map_; }

 private:
  struct Point {
    PatchTemplate templ;
    WarpState warp;
    bool templ_ok = false, tracked = false, inlier = false;
  };
  bool localise() noexcept;
  bool usable(int seg) const noexcept { return n_points_[static_cast<std::size_t>(seg)] >= p_.min_inliers; }
  void enter_segment(int seg) noexcept;
  int track_points(bool predict_from_pose, const Eigen::Isometry3d& T_pred, bool only_outliers) noexcept;
  bool estimate_pose(Eigen::Isometry3d& T) noexcept;
  void steering_inputs(double progress) noexcept;
  double progress_on(int seg, const Eigen::Isometry3d& T) const noexcept;
  void turn_inputs() noexcept;

  const KeyImageMap* map_ = nullptr;
  RepeatParams p_;
  DifferentialTracker tracker_;
  ImagePyramid cur_, key_;
  vision::SiftDetector sift_;
  vision::DescriptorMatcher matcher_;
  vision::ImageF32 unit_image_;
  std::vector<std::vector<vision::SiftFeature>> key_features_;
  std::vector<Point> points_, backup_;
  std::vector<int> n_points_;     // per segment: points used (<= max_points)
  std::vector<double> turn_rad_, length_, route_at_;  // per segment: taught turn (+ left), length, start along the route
  double route_pos_ = 0;          // along the route at the last pose (map units)
  double lookahead_units_ = 1;
  bool have_route_pos_ = false;
  std::vector<float> dx_, dy_;    // localisation scratch
  int seg_ = -1, lost_frames_ = 0;
  int anchor_seg_ = -1;           // the segment of the last tracked frame (where re-localisation searches)
  Eigen::Isometry3d anchor_T_ = Eigen::Isometry3d::Identity();  // and the pose there
  int behind_frames_ = 0;         // consecutive frames behind the segment's start
  bool have_pose_ = false;
  Eigen::Isometry3d T_ = Eigen::Isometry3d::Identity(), vel_ = Eigen::Isometry3d::Identity();
  double min_variance_ = 1e300;
  RepeatOutput out_;
};

}  // namespace robot::path_following
