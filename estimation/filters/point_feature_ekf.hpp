#pragma once
// The 3-state EKF of one static scene point: state X = the point in the world (odom) frame,
// constant-position model (a tiny process noise keeps it from locking), measurement = the point's
// ideal (undistorted) pinhole pixel in a camera of known pose. Jacobian of the projection
// analytic: d(u,v)/dX = f / z [1 0 -x/z; 0 1 -y/z] R_cw. Fixed-size Eigen: nothing allocates.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robot::filters {

struct PointEkfParams {
  double pixel_sigma = 1.0;         // measurement noise, px (corner jitter and quantisation)
  double process_sigma_m = 0.0005;  // per update: the point is static, but the odometry is not perfect
  double gate_chi2 = 16.0;          // innovation gate (2 dof); a measurement outside is refused
  // The gate's measurement noise, when above pixel_sigma: a filter told its pixels are good to
  // 0.2 px would otherwise refuse every sighting in a frame whose pose is off by a pixel.
  double gate_floor_px = 0;
};

// Ideal pinhole: pixel = (fx x/z + cx, fy y/z + cy) of the point in the camera optical frame.
struct PinholeK {
  double fx = 500, fy = 500, cx = 0, cy = 0;
};

class PointFeatureEkf {
 public:
  void init(const Eigen::Vector3d& x_world, const Eigen::Matrix3d& P) {
    x_ = x_world;
    P_ = P;
  }
  // Projection of the state into the camera T_world_cam; false if behind it. Optional Jacobian.
  static bool project(const Eigen::Vector3d& x_world, const Eigen::Isometry3d& T_world_cam, const PinholeK& k,
                      Eigen::Vector2d& px, Eigen::Matrix<double, 2, 3>* J = nullptr);
  // One update with the measured ideal pixel z. Returns false (state unchanged) when the point is
  // behind the camera or the innovation fails the gate.
  bool update(const Eigen::Vector2d& z, const Eigen::Isometry3d& T_world_cam, const PinholeK& k,
              const PointEkfParams& p);

  const Eigen::Vector3d& position() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return P_; }
  double last_nis() const { return nis_; }

 private:
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity();
  double nis_ = 0;
};

}  // namespace robot::filters
