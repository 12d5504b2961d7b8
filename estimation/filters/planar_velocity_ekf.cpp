#include "estimation/filters/planar_velocity_ekf.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace robot::filters {

void PlanarVelocityEkf::reset(double x_m, double y_m, double yaw_rad, std::int64_t t_ns) {
  x_.setZero();
  x_(Px) = x_m;
  x_(Py) = y_m;
  x_(Yaw) = yaw_rad;
  P_.setZero();
  const double gb = p_.gyro_bias_initial_sigma * p_.gyro_bias_initial_sigma;
  const double ab = p_.accel_bias_initial_sigma * p_.accel_bias_initial_sigma;
  const double kw = p_.wheel_yaw_scale_initial_sigma, kc = p_.wheel_curvature_initial_sigma;
  P_.diagonal() << 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4, gb, ab, ab, kw * kw, kc * kc, 0, 0, 0;
  clone_pose();
  t_ns_ = t_ns;
  initialised_ = true;
}

void PlanarVelocityEkf::propagate(double gz, double ax, double ay, double dt) noexcept {
  const double yaw = x_(Yaw), vx = x_(Vx), vy = x_(Vy), w = x_(Omega), b = x_(Bias);
  const double bax = x_(AccelBiasX), bay = x_(AccelBiasY);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double w_new = gz - b;
  State xn = x_;
  xn(Px) += (vx * c - vy * s) * dt;
  xn(Py) += (vx * s + vy * c) * dt;
  xn(Yaw) = std::remainder(yaw + w_new * dt, 2.0 * M_PI);
  // Body-frame velocity: the specific force plus the rotation of the frame (gravity is along z).
  xn(Vx) += (ax - bax + w * vy) * dt;
  xn(Vy) += (ay - bay - w * vx) * dt;
  xn(Omega) = w_new;
  Covariance F = Covariance::Identity();
  F(Px, Yaw) = (-vx * s - vy * c) * dt;
  F(Px, Vx) = c * dt;
  F(Px, Vy) = -s * dt;
  F(Py, Yaw) = (vx * c - vy * s) * dt;
  F(Py, Vx) = s * dt;
  F(Py, Vy) = c * dt;
  F(Yaw, Bias) = -dt;
  F(Vx, Vy) = w * dt;
  F(Vx, Omega) = vy * dt;
  F(Vx, AccelBiasX) = -dt;
  F(Vy, AccelBiasY) = -dt;
  F(Vy, Vx) = -w * dt;
  F(Vy, Omega) = -vx * dt;
  F(Omega, Omega) = 0;  // replaced by the gyro reading
  F(Omega, Bias) = -1;
  // Process noise: white gyro and accelerometer noise over dt, the model's own slack, bias walk.
  const double g2 = p_.gyro_noise_density * p_.gyro_noise_density / std::max(dt, 1e-4);  // per-sample variance
  const double a2 = p_.accel_noise_density * p_.accel_noise_density / std::max(dt, 1e-4) +
                    p_.accel_model_sigma * p_.accel_model_sigma;
  Covariance Q = Covariance::Zero();
  Q(Yaw, Yaw) = g2 * dt * dt;
  Q(Yaw, Omega) = Q(Omega, Yaw) = g2 * dt;
  Q(Omega, Omega) = g2;
  Q(Vx, Vx) = a2 * dt * dt;
  Q(Vy, Vy) = a2 * dt * dt;
  Q(Bias, Bias) = p_.gyro_bias_walk * p_.gyro_bias_walk * dt;
  Q(AccelBiasX, AccelBiasX) = Q(AccelBiasY, AccelBiasY) = p_.accel_bias_walk * p_.accel_bias_walk * dt;
  Q(WheelYawScale, WheelYawScale) = p_.wheel_yaw_scale_walk * p_.wheel_yaw_scale_walk * dt;
  Q(WheelCurvature, WheelCurvature) = p_.wheel_curvature_walk * p_.wheel_curvature_walk * dt;
  x_ = xn;
  P_ = F * P_ * F.transpose() + Q;
  P_ = (0.5 * (P_ + P_.transpose())).eval();  // eval: P_ is read transposed while written
}

void PlanarVelocityEkf::predict(double gz, double ax, double ay, std::int64_t t_ns) noexcept {
  if (!initialised_ || !std::isfinite(gz) || !std::isfinite(ax) || !std::isfinite(ay)) return;
  double dt = static_cast<double>(t_ns - t_ns_) * 1e-9;
  if (dt <= 0) return;
  t_ns_ = t_ns;
  while (dt > 1e-12) {
    const double h = std::min(dt, p_.max_dt_s);
    propagate(gz, ax, ay, h);
    dt -= h;
  }
}

template <int M>
double PlanarVelocityEkf::update(const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, kN>& H,
                                 const Eigen::Matrix<double, M, M>& R, double gate) noexcept {
  if (!initialised_ || !y.allFinite() || !R.allFinite()) return -1;
  const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return -1;
  const double nis = y.dot(llt.solve(y));
  if (nis > gate) return -nis;
  const Eigen::Matrix<double, kN, M> K = P_ * H.transpose() * llt.solve(Eigen::Matrix<double, M, M>::Identity());
  x_ += K * y;
  x_(Yaw) = std::remainder(x_(Yaw), 2.0 * M_PI);
  x_(CloneYaw) = std::remainder(x_(CloneYaw), 2.0 * M_PI);
  // Joseph form: stays symmetric positive definite in floating point.
  const Covariance IKH = Covariance::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = (0.5 * (P_ + P_.transpose())).eval();  // eval: P_ is read transposed while written
  return nis;
}

double PlanarVelocityEkf::observe_velocity(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double gate) noexcept {
  Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
  H(0, Vx) = H(1, Vy) = H(2, Omega) = 1;
  const Eigen::Vector3d y = z - Eigen::Vector3d(x_(Vx), x_(Vy), x_(Omega));
  return update<3>(y, H, R, gate);
}

double PlanarVelocityEkf::observe_wheels(double v, double w, double sv, double sw, double svy, double gate) noexcept {
  const double vx = x_(Vx), om = x_(Omega), kw = x_(WheelYawScale), kc = x_(WheelCurvature);
  Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
  H(0, Vx) = 1;
  H(1, Vy) = 1;
  H(2, Omega) = 1 + kw;
  // The yaw-scale error is learnt only in a clear turn: near zero, the estimated rate is mostly gyro
  // noise, and regressing the wheels on it would pull k_omega towards -1 (errors in variables).
  if (std::abs(w) > p_.wheel_yaw_scale_min_rate_radps) H(2, WheelYawScale) = om;
  H(2, Vx) = kc;
  H(2, WheelCurvature) = vx;
  const Eigen::Vector3d y(v - vx, 0.0 - x_(Vy), w - ((1 + kw) * om + kc * vx));
  const Eigen::Matrix3d R = Eigen::Vector3d(sv * sv, svy * svy, sw * sw).asDiagonal();
  return update<3>(y, H, R, gate);
}

void PlanarVelocityEkf::clone_pose() noexcept {
  x_.segment<3>(CloneX) = x_.segment<3>(Px);
  // The clone is the pose: same rows and columns, fully correlated.
  P_.middleRows<3>(CloneX) = P_.middleRows<3>(Px);
  P_.middleCols<3>(CloneX) = P_.middleCols<3>(Px);
  P_.block<3, 3>(CloneX, CloneX) = P_.block<3, 3>(Px, Px);
}

double PlanarVelocityEkf::observe_relative_pose(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double gate) noexcept {
  const double c = std::cos(x_(CloneYaw)), s = std::sin(x_(CloneYaw));
  const double ex = x_(Px) - x_(CloneX), ey = x_(Py) - x_(CloneY);
  // h = (R(cyaw)^T (p - c), yaw - cyaw)
  const Eigen::Vector3d h(c * ex + s * ey, -s * ex + c * ey, std::remainder(x_(Yaw) - x_(CloneYaw), 2.0 * M_PI));
  Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
  H(0, Px) = c;
  H(0, Py) = s;
  H(0, CloneX) = -c;
  H(0, CloneY) = -s;
  H(0, CloneYaw) = -s * ex + c * ey;
  H(1, Px) = -s;
  H(1, Py) = c;
  H(1, CloneX) = s;
  H(1, CloneY) = -c;
  H(1, CloneYaw) = -c * ex - s * ey;
  H(2, Yaw) = 1;
  H(2, CloneYaw) = -1;
  Eigen::Vector3d y = z - h;
  y(2) = std::remainder(y(2), 2.0 * M_PI);
  return update<3>(y, H, R, gate);
}

double PlanarVelocityEkf::observe_lateral(double sigma_vy, double gate) noexcept {
  Eigen::Matrix<double, 1, kN> H = Eigen::Matrix<double, 1, kN>::Zero();
  H(0, Vy) = 1;
  const Eigen::Matrix<double, 1, 1> y(-x_(Vy));
  const Eigen::Matrix<double, 1, 1> R(sigma_vy * sigma_vy);
  return update<1>(y, H, R, gate);
}

}  // namespace robot::filters
