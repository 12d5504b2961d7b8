#pragma once
// An extended Kalman filter over a ground robot's planar pose and body velocities with IMU biases
// and the wheels' systematic errors:
// x = (px, py, yaw, vx, vy, omega, b_gyro, b_ax, b_ay, k_omega, k_curv, cx, cy, cyaw), pose in the
// odom frame, velocities in base_link, (cx, cy, cyaw) a clone of the pose taken at some earlier
// instant (a camera keyframe) so that a motion measured from then on is observed with its own error
// (stochastic cloning), not as a chain of velocities whose errors the filter would take as
// independent. The accelerometer biases matter: with vy pinned by the
// no-side-slip constraint, an uncorrected 0.02 m/s^2 lateral bias would read as a 0.08 rad/s gyro
// bias at 0.25 m/s.
// The IMU drives the prediction (rate of turn and specific force as control input, at the IMU
// rate); observations of the body velocities come from the ToF registration (covariance from its
// RMS residual, as in the method) and, optionally, from the wheels (vx and omega, with vy = 0 for a
// differential drive). Wheel odometry computed with the nominal geometry is wrong by a few percent
// in a way that does not average out (true wheel radii and track width, skid on turns), so the
// wheels' yaw rate is observed through two error states, as a real base's odometry is calibrated
// on line:   omega_wheels = (1 + k_omega) omega + k_curv vx
// (k_omega: track width error and turn skid; k_curv, rad/m: the radius difference between the
// wheels, which curves a straight drive). Without them the wheels' yaw rate, trusted at 0.01 rad/s
// while 5 % off in a turn, drags the gyro bias and the heading. The gyro (its bias fixed at
// standstill) makes them observable. The wheels' speed scale is not a state: only a speed
// reference would reveal it, and the accelerometer's velocity change is none (its samples are not
// the interval's mean; a scale state learnt 5 % from that on tof_square with exact wheels), nor is
// the ToF over a run (its own scale wanders by about 1 %): the caller puts it in the wheels' sigma.
// Without observations the filter carries on on the IMU alone and its covariance grows.
// Fixed-size Eigen throughout: nothing allocates.
#include <cstdint>

#include <Eigen/Core>

namespace robot::filters {

struct PlanarEkfParams {
  double gyro_noise_density = 0.0011;    // rad/s/sqrt(Hz)
  double gyro_bias_walk = 0.0002;        // rad/s/sqrt(s)
  double gyro_bias_initial_sigma = 0.01; // rad/s
  double accel_noise_density = 0.0008;   // m/s^2/sqrt(Hz)
  double accel_bias_walk = 0.0004;       // m/s^2/sqrt(s)
  double accel_bias_initial_sigma = 0.05; // m/s^2 (MTi turn-on bias is about 0.02)
  double accel_model_sigma = 0.05;       // m/s^2: tilt and lever-arm effects the model leaves out
  // The wheels' yaw-rate errors: prior sigma and random walk. k_omega (relative; 0.01 = 1 %)
  // walks faster than k_curv: the skid changes with the turn rate and the floor.
  double wheel_yaw_scale_initial_sigma = 0.05;
  double wheel_yaw_scale_walk = 0.002;        // 1/sqrt(s)
  double wheel_yaw_scale_min_rate_radps = 0.2;  // learnt only while the wheels turn faster than this
  double wheel_curvature_initial_sigma = 0.05; // rad/m (1 % radius difference on a 0.45 m track: 0.022)
  double wheel_curvature_walk = 0.0002;        // rad/m/sqrt(s)
  double max_dt_s = 0.1;                 // a longer gap is integrated in steps of this size
};

class PlanarVelocityEkf {
 public:
  static constexpr int kN = 14;
  enum Index { Px = 0, Py, Yaw, Vx, Vy, Omega, Bias, AccelBiasX, AccelBiasY, WheelYawScale, WheelCurvature, CloneX, CloneY, CloneYaw };
  using State = Eigen::Matrix<double, kN, 1>;
  using Covariance = Eigen::Matrix<double, kN, kN>;

  void configure(const PlanarEkfParams& p) { p_ = p; }
  void reset(double x_m, double y_m, double yaw_rad, std::int64_t t_ns);
  // IMU sample in base_link axes at t_ns: rate of turn about z, specific force along x and y.
  void predict(double gyro_z_radps, double accel_x_mps2, double accel_y_mps2, std::int64_t t_ns) noexcept;
  // Body velocities (vx, vy, omega) with their covariance. Returns the normalised innovation
  // squared (chi-square, 3 dof) or a negative value if rejected as an outlier (> gate).
  double observe_velocity(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double gate = 16.3) noexcept;
  // Wheel odometry: forward speed (scale-corrected by the caller) and yaw rate (nominal geometry,
  // through the yaw error states), plus the no-side-slip constraint vy = 0. The sigmas are the
  // wheels' noise on top of the errors the states model.
  double observe_wheels(double v_mps, double omega_radps, double sigma_v, double sigma_omega, double sigma_vy = 0.02,
                        double gate = 16.3) noexcept;

  // Clones the current pose (with its covariance): the anchor of later observe_relative_pose() calls.
  void clone_pose() noexcept;
  // The motion since the clone, in the clone's base_link: (dx, dy, dyaw) with covariance R.
  double observe_relative_pose(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double gate = 16.3) noexcept;

  // The no-side-slip constraint alone: vy = 0 with the given sigma.
  double observe_lateral(double sigma_vy, double gate = 10.8) noexcept;

  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  std::int64_t time_ns() const { return t_ns_; }
  bool initialised() const { return initialised_; }

 private:
  template <int M>
  double update(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, kN>& H,
                const Eigen::Matrix<double, M, M>& R, double gate) noexcept;
  void propagate(double gz, double ax, double ay, double dt) noexcept;

  PlanarEkfParams p_;
  State x_ = State::Zero();
  Covariance P_ = Covariance::Identity();
  std::int64_t t_ns_ = 0;
  bool initialised_ = false;
};

}  // namespace robot::filters
