#include "estimation/articulated_tracking/joint_ekf.hpp"

#include <algorithm>
#include <cmath>

namespace robot::articulated {

void JointEkf::configure(int joints, int lengths, const JointEkfParams& p, const double* min_rad, const double* max_rad) {
  p_ = p;
  nj_ = joints;
  nl_ = lengths;
  n_ = 2 * joints + lengths;
  x_ = StateVector::Zero(n_);
  x_prior_ = x_;
  P_ = StateMatrix::Identity(n_, n_);
  F_ = StateMatrix::Identity(n_, n_);
  Q_ = StateMatrix::Zero(n_, n_);
  I_KH_ = StateMatrix::Identity(n_, n_);
  for (int j = 0; j < joints; ++j) {
    min_[j] = min_rad[j];
    max_[j] = max_rad[j];
  }
}

void JointEkf::reset(const StateVector& x, const StateMatrix& P) {
  x_ = x;
  P_ = P;
}

void JointEkf::predict(double dt) {
  if (dt <= 0) return;
  F_.setIdentity();
  Q_.setZero();
  const double a2 = p_.accel_noise_radps2 * p_.accel_noise_radps2;
  for (int j = 0; j < nj_; ++j) {
    F_(j, nj_ + j) = dt;
    x_(j) += dt * x_(nj_ + j);
    // Discrete white acceleration: the joint and its rate move together.
    Q_(j, j) = 0.25 * dt * dt * dt * dt * a2;
    Q_(j, nj_ + j) = Q_(nj_ + j, j) = 0.5 * dt * dt * dt * a2;
    Q_(nj_ + j, nj_ + j) = dt * dt * a2;
  }
  for (int l = 0; l < nl_; ++l) Q_(2 * nj_ + l, 2 * nj_ + l) = p_.length_noise_mps * p_.length_noise_mps * dt;
  // P = F P F' + Q, in place with the fixed-capacity temporaries.
  StateMatrix FP;
  FP.noalias() = F_ * P_;
  P_.noalias() = FP * F_.transpose();
  P_ += Q_;
}

bool JointEkf::update(const Eigen::Vector2d& z, const Eigen::Vector2d& h_prior, const MeasurementJacobian& H,
                      const Eigen::Matrix2d& R, double* chi2_out) {
  // Innovation against the linearisation at the prior, moved by what earlier features changed.
  const Eigen::Vector2d nu = z - h_prior - H * (x_ - x_prior_);
  Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxState, 2> PHt;
  PHt.noalias() = P_ * H.transpose();
  const Eigen::Matrix2d S = H * PHt + R;
  const Eigen::Matrix2d Si = S.inverse();
  const double chi2 = nu.dot(Si * nu);
  if (chi2_out) *chi2_out = chi2;
  if (!(chi2 <= p_.gate_chi2)) return false;
  Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxState, 2> K;
  K.noalias() = PHt * Si;
  x_.noalias() += K * nu;
  // Joseph form: P = (I - K H) P (I - K H)' + K R K'.
  I_KH_.setIdentity();
  I_KH_.noalias() -= K * H;
  StateMatrix T;
  T.noalias() = I_KH_ * P_;
  P_.noalias() = T * I_KH_.transpose();
  Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxState, 2> KR;
  KR.noalias() = K * R;
  P_.noalias() += KR * K.transpose();
  return true;
}

void JointEkf::apply_limits() {
  for (int j = 0; j < nj_; ++j) {
    if (x_(j) < min_[j]) {
      x_(j) = min_[j];
      x_(nj_ + j) = std::max(0.0, x_(nj_ + j));
    } else if (x_(j) > max_[j]) {
      x_(j) = max_[j];
      x_(nj_ + j) = std::min(0.0, x_(nj_ + j));
    }
  }
  // A length stays physical whatever the innovations said.
  for (int l = 0; l < nl_; ++l) x_(2 * nj_ + l) = std::max(x_(2 * nj_ + l), 0.02);
}

}  // namespace robot::articulated
