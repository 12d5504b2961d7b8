#pragma once
// ToF ego-motion between consecutive frames: SIFT features on the normalised amplitude image,
// matched with the ratio test (0.6) and a mutual check, lifted to 3D through the depth image
// (valid pixels only, with a depth-gradient check against flying pixels at edges), and registered
// in closed form (SVD) inside RANSAC. The result is the camera's motion and its planar part in
// base_link, with the registration's RMS residual and a status that says whether it can be used.
// Frames are registered against a keyframe, not against the previous frame, until the overlap
// shrinks: while the robot stands still or moves slowly the error does not grow frame by frame.
// Everything is allocated in configure(); step() allocates nothing.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "drivers/hal/tof_frame.hpp"
#include "estimation/vision/amplitude_image.hpp"
#include "estimation/vision/descriptor_matcher.hpp"
#include "estimation/vision/rigid_registration.hpp"
#include "estimation/vision/sift_detector.hpp"

namespace robot::tof {

struct TofIntrinsics {
  int width = 176, height = 144;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct TofEgoMotionParams {
  TofEgoMotionParams() { sift.contrast_threshold = 0.015; }  // amplitude images are low in contrast
  vision::SiftParams sift;
  double ratio = 0.6;
  bool mutual_check = true;
  double min_depth_m = 0.2, max_depth_m = 7.0;
  // Depth at a feature: a plane fitted to the valid pixels of a (2 r + 1)^2 window, evaluated at
  // the sub-pixel position. A window whose residual exceeds what the sensor's noise explains
  // straddles an edge (flying pixels) and is rejected. ToF range noise follows shot noise:
  // sigma = noise_at_reference_m * sqrt(reference_amplitude / amplitude).
  int depth_window_radius = 2;
  double min_valid_fraction = 0.7;
  double noise_at_reference_m = 0.008, reference_amplitude = 20000;
  double edge_residual_sigmas = 2.5, edge_residual_floor_m = 0.005;
  double feature_localisation_px = 0.3;  // 1-sigma of a SIFT location on these images
  vision::RansacParams ransac;
  double max_frame_gap_s = 0.25;      // a longer gap (dropped frames, blackout): no registration across it
  // A new keyframe when the inliers fall below this share of the keyframe's first registration,
  // or the camera has moved this far from it. (The translation limit trades drift per keyframe
  // against a bias that grows with the baseline; 0.15 m was the best of 0.10 / 0.15 / 0.25 m on the
  // tof_square runs of seeds 1 to 3.)
  double keyframe_inlier_share = 0.6;
  double keyframe_max_translation_m = 0.15, keyframe_max_rotation_rad = 0.07;
};

// One planar motion increment of base_link, from the previous frame to this one.
struct PlanarDelta {
  double dx_m = 0, dy_m = 0, dyaw_rad = 0;  // in the previous base_link frame
};

struct TofMotion {
  std::int64_t timestamp_ns = 0, previous_ns = 0;
  bool has_previous = false;
  vision::RigidRegistration registration;   // camera: maps this frame's points into the previous frame
  Eigen::Isometry3d base_delta = Eigen::Isometry3d::Identity();  // base_link(prev) <- base_link(now)
  PlanarDelta planar;
  // What was registered: this frame against the keyframe taken at keyframe_ns (the registration's
  // rms and inliers are this one's). Consecutive frames' motions are differences of these, so their
  // errors do not add up within a keyframe; a fusion that wants the camera's full weight observes
  // keyframe_delta against its pose at keyframe_ns. becomes_keyframe: the next frames are
  // registered against this one.
  std::int64_t keyframe_ns = 0;
  PlanarDelta keyframe_delta;  // base_link(keyframe) <- base_link(now), valid with the registration
  bool becomes_keyframe = false;
  int features = 0, matches = 0, pairs_3d = 0;
  bool valid() const { return has_previous && registration.valid(); }
  double dt_s() const { return static_cast<double>(timestamp_ns - previous_ns) * 1e-9; }
};

// What the fusion needs of a TofMotion, as a plain record that can cross between loops.
struct PlanarMotion {
  std::int64_t timestamp_ns = 0, previous_ns = 0;
  bool has_previous = false, valid = false;
  PlanarDelta planar;
  std::int64_t keyframe_ns = 0;
  PlanarDelta keyframe_delta;
  bool becomes_keyframe = false;
  double rms_m = 0, spread_m = 0;
  int inliers = 0;
  double translation[3] = {0, 0, 0};         // base_delta, for the 6-DOF track
  double rotation_xyzw[4] = {0, 0, 0, 1};
  double dt_s() const { return static_cast<double>(timestamp_ns - previous_ns) * 1e-9; }
};
PlanarMotion summarize(const TofMotion& m);

class TofEgoMotion {
 public:
  // base_to_optical: the ToF camera's optical frame in base_link (calibration).
  void configure(const TofIntrinsics& k, const Eigen::Isometry3d& base_to_optical, const TofEgoMotionParams& p = {});
  void reset();
  // A frame with Float32 depth (z, metres, NaN invalid) and Mono16 amplitude of the configured size.
  TofMotion step(const hal::TofFrame& frame) noexcept;
  std::uint64_t frames() const { return frames_; }

 private:
  // The feature's 3D point and its expected error (depth noise of the fitted plane, and the
  // feature's image localisation along the other two axes).
  bool lift(const hal::ImageView& depth, const hal::ImageView& amplitude, double u, double v, Eigen::Vector3d& out,
            double& sigma_m) const noexcept;

  TofIntrinsics k_;
  TofEgoMotionParams p_;
  Eigen::Isometry3d base_to_optical_ = Eigen::Isometry3d::Identity();
  vision::AmplitudeNormaliser normaliser_;
  vision::ImageF32 image_;
  vision::SiftDetector detector_[2];  // the keyframe's and the current frame's
  std::span<const vision::SiftFeature> features_[2];
  std::vector<Eigen::Vector3d> points_[2];
  std::vector<unsigned char> point_ok_[2];
  std::vector<double> point_sigma_[2];
  vision::DescriptorMatcher matcher_;
  vision::RansacRigid ransac_;
  std::vector<Eigen::Vector3d> src_, dst_;
  std::vector<double> pair_sigma_;
  int kf_ = 0;                        // which buffer holds the keyframe
  bool have_kf_ = false;
  int kf_reference_inliers_ = 0;
  Eigen::Isometry3d kf_from_prev_ = Eigen::Isometry3d::Identity();  // camera: previous frame -> keyframe
  std::int64_t prev_ns_ = 0;
  std::int64_t kf_ns_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace robot::tof
