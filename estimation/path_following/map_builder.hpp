#pragma once
// Teach: builds the key-image map online from the camera's frames. Harris points of the current
// key image are tracked into every frame with the differential tracker (always against their
// appearance in the key image); the relative pose between the key image and the frame is
// estimated in a robust loop on every frame with enough parallax (TeachParams::solver: the
// 5-point algorithm offline, the 8-point one in robotd) and the points are triangulated.
//
// Key-image selection: a new key image is due when too few of the points established in the key
// image survive (min_survival), when the points have grown by more than max_scale_change (the
// robot came close), or when the reconstruction error rises. The segment then closes on the last
// frame whose geometry was good -- enough triangulated points with a small error, or a clean
// rotation when the robot turned on the spot -- and that frame becomes the new key image. A key
// image that is due while no frame since it has had good geometry (a cart fills the view, the turn
// has not yet built parallax) is kept longer: the segment is bridged to the first frame with good
// geometry instead of being closed empty; only when the points are all but gone is a segment
// closed without points (counted in TeachStats::failed_segments).
// The points surviving into the new key image carry their 3D position there, which fixes the new
// segment's scale to the previous one's.
// Everything is sized in configure() (key images and segment points up to max_key_images);
// step() allocates nothing within that capacity.
#include <cstdint>
#include <vector>

#include "estimation/path_following/differential_tracker.hpp"
#include "estimation/path_following/eight_point_pose.hpp"
#include "estimation/path_following/harris_detector.hpp"
#include "estimation/path_following/image_pyramid.hpp"
#include "estimation/path_following/key_image_map.hpp"
#include "estimation/path_following/turn_on_spot.hpp"

namespace robot::path_following {

struct TeachParams {
  TrackerParams tracker;
  HarrisParams harris;
  RelativePoseParams pose;
  // The essential-matrix solver: the 8-point one here; the offline tool passes OpenCV's 5-point
  // (relative_pose.hpp).
  RelativePoseSolver solver = &estimate_relative_pose_8pt;
  int pyramid_levels = 3;
  // Of the points established in the key image (those that survived their first frame: a corner
  // on a passing cart or a weak one dies at once and says nothing about the baseline).
  double min_survival = 0.3;
  int min_points = 20;
  double max_scale_change = 1.4;     // median point scale relative to the key image
  double max_reprojection_px = 1.0;  // the reconstruction error that makes a key image due
  double min_parallax_px = 3.0;      // median displacement before the geometry is worth estimating
  int min_segment_points = 20;       // good triangulated points a segment must keep to close there
  double min_rotation_deg = 2.0;     // a turn on the spot this large (about the vertical) may close a rotation-only segment
  double min_turn_axis_vertical = 0.9;  // |vertical component| of its rotation axis: a camera tilted up to 25 deg
  double standstill_rotation_deg = 0.5;  // a segment without parallax turning less than this: the robot stood still
  int max_frames_between_keys = 0;   // 0: no limit
  int max_key_images = 400;          // preallocated; beyond it the map grows by allocation (counted)
};

struct TeachStats {
  std::int64_t frames = 0;
  std::int64_t tracked_sum = 0;   // points tracked per frame, summed
  int failed_segments = 0;        // closed without points: no frame since the key image had geometry
  int rotation_segments = 0;      // turned on the spot: bearings only
  // Why key images were taken.
  int keys_for_survival = 0, keys_for_scale = 0, keys_for_reprojection = 0, keys_for_frame_limit = 0;
  std::int64_t bridged_frames = 0;  // frames a due key image was kept for lack of good geometry
  int keys_beyond_capacity = 0;     // key images stored by allocation (max_key_images exceeded)
};

class MapBuilder {
 public:
  void configure(const PinholeCamera& cam, const TeachParams& p);
  // One camera frame (width x height, 8-bit). odometry_distance_m: distance driven so far, if
  // known (0 otherwise); it goes into the key image's record, never into the geometry.
  void step(const std::uint8_t* grey, int stride, std::int64_t frame_index, std::int64_t timestamp_ns,
            double odometry_distance_m = 0);
  // Closes the last segment at the last frame with good geometry (or the last frame).
  void finish();
  const KeyImageMap& map() const { return map_; }
  KeyImageMap& map() { return map_; }
  const TeachStats& stats() const { return stats_; }
  int tracked_points() const { return alive_now_; }

 private:
  struct Point {
    PatchTemplate templ;
    Eigen::Vector2f key_xy = Eigen::Vector2f::Zero();
    WarpState cur, last, cand;     // this frame, the last frame processed, the candidate frame
    bool alive = false, last_alive = false, cand_alive = false;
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
  // Usable: a pose with fewer good points than min_segment_points (a segment may close there when
  // no frame since the key image did better).
  enum class Geometry : std::uint8_t { None, Poor, Usable, Good, Rotation };

  Geometry evaluate_geometry(double& median_scale);
  void remember_candidate();
  void start_key_at_candidate();
  void start_key_here();
  void detect_new_points(float vx, float vy);
  void close_segment(const Frame& f, bool from_candidate);
  bool rotation_between(Eigen::Matrix3d& R);
  bool turned_on_spot(const Eigen::Matrix3d& R) const;
  void track_frame(bool add_velocity);
  void gather(bool from_candidate);
  KeyImage new_key_image(const Frame& f);
  Segment new_segment();

  PinholeCamera cam_;
  TeachParams p_;
  DifferentialTracker tracker_;
  HarrisDetector harris_;
  ImagePyramid key_pyr_, cur_pyr_;
  std::vector<Point> points_;
  std::vector<HarrisCorner> existing_;
  Frame cur_, last_, cand_;
  bool have_cand_ = false, cand_good_ = false;
  int key_points_ = 0, established_ = 0, alive_now_ = 0, frames_since_key_ = 0;
  std::int64_t key_index_ = -1;
  bool keyed_this_frame_ = false;
  double last_baseline_units_ = 1.0;
  // Scratch, sized in configure().
  std::vector<Eigen::Vector2d> a_, b_;
  std::vector<int> used_;
  std::vector<double> scales_, disp_, ratios_;
  std::vector<Eigen::Vector3d> ua_, ub_;
  RelativePose rp_;
  // Storage for the key images and segments still to come.
  std::vector<std::vector<std::uint8_t>> grey_pool_;
  std::vector<std::vector<SegmentPoint>> points_pool_;
  KeyImageMap map_;
  TeachStats stats_;
};

}  // namespace robot::path_following
