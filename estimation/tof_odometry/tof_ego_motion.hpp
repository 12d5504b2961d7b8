#pragma once
// ToF ego-motion between consecutive frames: SIFT features on the normalised amplitude image,
// matched with the ratio test (0.6) and a mutual check, lifted to 3D through the depth image
// (valid pixels only, with a depth-gradient check against flying pixels at edges), and registered
// in closed form (SVD) inside RANSAC. The result is the camera's motion and its planar part in
// base_link, with the registration's RMS residual and a status that says whether it can be used.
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
  double max_depth_step_m = 0.03;     // to any 4-neighbour, plus max_depth_step_per_m * depth
  double max_depth_step_per_m = 0.02;
  vision::RansacParams ransac;
  double max_frame_gap_s = 0.25;      // a longer gap (dropped frames, blackout): no registration across it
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
  int features = 0, matches = 0, pairs_3d = 0;
  bool valid() const { return has_previous && registration.valid(); }
  double dt_s() const { return static_cast<double>(timestamp_ns - previous_ns) * 1e-9; }
};

class TofEgoMotion {
 public:
  // base_to_optical: the ToF camera's optical frame in base_link (calibration).
  void configure(const TofIntrinsics& k, const Eigen::Isometry3d& base_to_optical, const TofEgoMotionParams& p = {});
  void reset();
  // A frame with Float32 depth (z, metres, NaN invalid) and Mono16 amplitude of the configured size.
  TofMotion step(const hal::TofFrame& frame) noexcept;
  std::uint64_t frames() const { return frames_; }

 private:
  bool lift(const hal::ImageView& depth, double u, double v, Eigen::Vector3d& out) const noexcept;

  TofIntrinsics k_;
  TofEgoMotionParams p_;
  Eigen::Isometry3d base_to_optical_ = Eigen::Isometry3d::Identity();
  vision::AmplitudeNormaliser normaliser_;
  vision::ImageF32 image_;
  vision::SiftDetector detector_[2];  // alternate: the previous frame's features stay valid
  std::span<const vision::SiftFeature> features_[2];
  std::vector<Eigen::Vector3d> points_[2];
  std::vector<unsigned char> point_ok_[2];
  vision::DescriptorMatcher matcher_;
  vision::RansacRigid ransac_;
  std::vector<Eigen::Vector3d> src_, dst_;
  int cur_ = 0;
  bool have_prev_ = false;
  std::int64_t prev_ns_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace robot::tof
