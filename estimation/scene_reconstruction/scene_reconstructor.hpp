#pragma once
// Hybrid monocular scene reconstruction: camera poses from the wheel odometry and the camera's
// extrinsics (roll, pitch and the odometry's heading increment corrected per frame on the Sampson
// error and the converged features' reprojection: the features live in that corrected frame,
// FrameResult::T_odom_world carries them into the odometry's), FAST corners in every
// frame, guided matching of the tracked features to them, a multi-baseline correlation search for
// the depth of each new feature and one 3-state EKF per feature that refines it from then on. The
// search's outliers are corrected by the filters; the filters' slow convergence from a guessed
// depth is cured by the search. configure() allocates everything; step() never allocates.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/render/camera_model.hpp"
#include "estimation/scene_reconstruction/attitude_correction.hpp"
#include "estimation/scene_reconstruction/camera_rig.hpp"
#include "estimation/scene_reconstruction/feature_pool.hpp"
#include "estimation/scene_reconstruction/frame_history.hpp"
#include "estimation/scene_reconstruction/guided_matcher.hpp"
#include "estimation/scene_reconstruction/multi_baseline_depth.hpp"
#include "estimation/vision/fast_detector.hpp"

namespace robot::scene {

// How a new feature gets its first depth: the method's multi-baseline search, or one of the two
// baselines its authors compare with (a constant depth, the ground plane).
enum class DepthInit : std::uint8_t { MultiBaseline, ConstantDepth, GroundPlane };

struct ReconstructionParams {
  vision::FastParams fast;
  GuidedMatchParams matching;
  DepthSearchParams depth;
  AttitudeParams attitude;
  // The refined matches are good to about 0.2 px (`robot reconstruct`: tracking error against the
  // true projections 0.2 px, a frame after birth 0.1 px); a filter told 1 px trusts the depth
  // search's start too long. Its gate still allows for the frame's pose error (a few tenths of a
  // degree of attitude: a pixel or two).
  filters::PointEkfParams ekf{.pixel_sigma = 0.2, .gate_floor_px = 0.6};
  DepthInit init = DepthInit::MultiBaseline;
  bool correct_attitude = true;
  bool subpixel = true;          // matches refined to sub-pixel against the previous frame
  // A match whose refinement fails (no fit within 1.5 px of the corner, an edge) is dropped rather
  // than used at the corner's whole pixel: those are most of the tracks that end several pixels
  // off (a neighbouring corner), and the filter would take them at its sub-pixel weight.
  bool drop_unrefined = true;
  double constant_depth_m = 3.0, constant_depth_sigma_m = 2.0;
  double ground_plane_sigma_ratio = 0.3;
  // The search's own sigma (its basin's width) is optimistic where the poses are a little off; the
  // filter starts no tighter than this fraction of the depth so that it can still move.
  double search_min_sigma_ratio = 0.1;
  int pool_capacity = 800;
  int max_new_per_frame = 60;
  int features_per_cell = 2;     // new features are added where a cell of the FAST grid has fewer
  int max_lost_frames = 3;       // an inactive feature is retired after this many frames unseen
  double max_position_sigma_m = 3.0;  // ... and one whose covariance explodes at once
  int map_min_updates = 6;       // a feature goes to the map after this many updates ...
  double map_max_sigma_m = 0.05; // ... with its largest standard deviation below this
  // ... and seen under at least this angle between its first and its current view (0: no test).
  // The filter's covariance is only as good as its linearisation: from a short baseline (the robot
  // starting off, the camera pitching as it accelerates) it is confident and wrong, while the
  // angle says how well the depth is triangulated whatever the filter thinks.
  double map_min_parallax_deg = 0;
  // Features that pin the attitude by their reprojection (AnchorPoint): this many updates at least,
  // the largest standard deviation of the estimate below anchor_max_sigma_m; their residual's sigma
  // is the pixel noise, the estimate's own spread in the image and anchor_floor_px for the
  // odometry's error since they were seen (negative anchor_min_updates: no anchors).
  int anchor_min_updates = 8;
  double anchor_max_sigma_m = 0.05;
  double anchor_floor_px = 1.0;
};

struct FrameInput {
  std::int64_t timestamp_ns = 0;
  const std::uint8_t* pixels = nullptr;
  int stride = 0;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  // odometry at the frame time
};

struct FrameResult {
  std::uint32_t frame = 0;
  int corners = 0, tracked = 0, lost = 0, retired = 0, new_features = 0, depth_refused = 0, gated = 0;
  AttitudeResult attitude;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  // corrected
  // The reconstruction's frame ("world": the features, T_world_cam) in the odometry's: they part
  // as the images correct the odometry's heading.
  Eigen::Isometry3d T_odom_world = Eigen::Isometry3d::Identity();
  bool healthy = false;  // enough features tracked for the poses and points to be trusted
};

class SceneReconstructor {
 public:
  void configure(const ReconstructionParams& p, const render::CameraIntrinsics& k, const Eigen::Isometry3d& T_base_optical);
  void reset();
  FrameResult step(const FrameInput& in);

  std::span<const SceneFeature> features() const { return pool_.all(); }
  // Features that met the map's convergence test in the last step (indices into features()).
  std::span<const std::int32_t> newly_converged() const { return {converged_.data(), converged_.size()}; }
  const CameraRig& rig() const { return rig_; }
  // The features' frame in the odometry's, as of the last step (FrameResult::T_odom_world).
  const Eigen::Isometry3d& odom_from_world() const { return T_odom_world_; }
  const ReconstructionParams& params() const { return p_; }

 private:
  void add_features(std::span<const vision::FastCorner> corners, const std::uint8_t* img, int stride, FrameResult& r);
  void build_queries(const Eigen::Isometry3d& T_pred, const Eigen::Isometry3d& T_prev, bool have_prev);
  void match_and_refine(const FrameInput& in, bool have_prev);
  Eigen::Isometry3d match_and_correct(const FrameInput& in, Eigen::Isometry3d& T_base, const Eigen::Isometry3d& T_pred,
                                      const Eigen::Isometry3d& T_prev, bool have_prev, FrameResult& r);
  bool initial_position(int x, int y, Eigen::Vector3d& xw, Eigen::Matrix3d& P, FrameResult& r);
  void store_patch(SceneFeature& f, const std::uint8_t* img, int stride, int x, int y) const;

  ReconstructionParams p_;
  CameraRig rig_;
  vision::FastDetector fast_;
  GuidedMatcher matcher_;
  MultiBaselineDepth depth_;
  AttitudeCorrection attitude_;
  FeaturePool pool_;
  FrameHistory history_;
  std::uint32_t frame_ = 0;
  double roll_ = 0, pitch_ = 0;  // the last frame's corrected attitude
  bool have_base_ = false;
  Eigen::Isometry3d last_odom_ = Eigen::Isometry3d::Identity(), last_base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_world_ = Eigen::Isometry3d::Identity();
  std::vector<MatchCandidate> candidates_;
  std::vector<MatchQuery> queries_;
  std::span<const std::int32_t> match_;   // per query: its corner or -1 (the matcher's storage)
  std::vector<Eigen::Vector2f> refined_;  // per query: the sub-pixel position of its match
  std::vector<std::int32_t> query_feature_;
  std::vector<CorrespondencePair> pairs_;
  std::vector<AnchorPoint> anchors_;
  std::vector<std::uint8_t> corner_used_;
  std::vector<std::int32_t> cell_count_;
  std::vector<std::int32_t> converged_;
};

}  // namespace robot::scene
