#pragma once
// Per-frame correction of the camera's roll and pitch, which the wheel odometry cannot see (the
// body rocks on its suspension when it brakes or accelerates, and vibrates). The camera pose is
// T_world_base(odometry) * R(roll, pitch) * T_base_optical; the two angles of the new frame are
// found by Gauss-Newton on the Sampson error of the frame-to-frame correspondences, the previous
// frame's pose held fixed. The translation comes from the odometry and is used only for its
// direction (the epipolar constraint has no scale). Departures from the published method, each for
// what the simulated base does and the method's odometry does not: features whose 3D estimates have
// converged add their reprojection (anchors, below), and the odometry's heading increment is
// corrected beside the two angles (a wheel a per cent small turns the odometry by up to a degree a
// second on a straight drive, which the tilted camera would read as roll). A Huber weight keeps a
// few mismatches from steering it and a weak prior towards level keeps the angles bounded when the
// geometry says little; a second pass drops the pairs the first leaves far off. Allocation-free.
#include <span>

#include <Eigen/Geometry>

namespace robot::scene {

struct AttitudeParams {
  int min_pairs = 15;
  double min_translation_m = 0.01;
  double pixel_sigma = 1.0;      // px, of the Sampson residual
  double huber_px = 1.5;
  double trim_px = 2.5;           // second pass: residuals beyond this are mismatches
  double prior_sigma_rad = 0.02; // about 1.1 degrees: the disturbance is that size
  double max_correction_rad = 0.06;
  // The epipolar constraint only fixes each frame's attitude relative to the previous one; the
  // chain would keep any offset (and random-walk). The disturbance has zero mean, so the chained
  // estimate leaks towards level by this fraction per frame.
  double level_leak = 0.05;
  int iterations = 6;
  // The heading increment's error beside the two angles (the odometry's yaw is off too), with
  // this prior (0.23 degrees a frame; a per cent of wheel radius is 0.05 degrees a frame at 0.6 m/s).
  bool estimate_yaw = true;
  double yaw_prior_sigma_rad = 0.004;
  // Anchors: residuals beyond this many of their sigmas are dropped in the second pass.
  double anchor_trim_sigmas = 3.0;
};

struct CorrespondencePair {
  Eigen::Vector2d prev, cur;  // ideal normalised coordinates (x/z, y/z)
};

// A feature whose 3D estimate has converged, with its match in the new frame. For forward motion
// the epipolar constraint leaves one combination of roll and pitch nearly free (it moves the image
// along the epipolar lines): the reprojection of points known in 3D pins it.
struct AnchorPoint {
  Eigen::Vector3d world;   // the feature's estimate
  Eigen::Vector2d cur;     // its match, ideal normalised coordinates
  double sigma_px = 1.0;   // of the reprojection residual
};

struct AttitudeResult {
  bool valid = false;
  double roll_rad = 0, pitch_rad = 0;
  double yaw_rad = 0;  // the odometry's heading error since the last frame (estimate_yaw)
  double rms_px_before = 0, rms_px_after = 0;
  int pairs = 0;
  int anchors = 0;
};

// The camera pose for a base pose and body roll/pitch.
Eigen::Isometry3d camera_pose(const Eigen::Isometry3d& T_world_base, double roll, double pitch, const Eigen::Isometry3d& T_base_optical);

class AttitudeCorrection {
 public:
  void configure(const AttitudeParams& p) { p_ = p; }
  AttitudeResult estimate(const Eigen::Isometry3d& T_world_cam_prev, const Eigen::Isometry3d& T_world_base,
                          const Eigen::Isometry3d& T_base_optical, double focal_px, std::span<const CorrespondencePair> pairs,
                          std::span<const AnchorPoint> anchors = {}) const;

 private:
  AttitudeParams p_;
};

// Sampson distance (normalised units) of one correspondence under the relative pose X2 = R X1 + t.
double sampson(const Eigen::Matrix3d& E, const Eigen::Vector2d& x1, const Eigen::Vector2d& x2);

}  // namespace robot::scene
