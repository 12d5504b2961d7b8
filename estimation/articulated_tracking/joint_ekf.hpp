#pragma once
// Extended Kalman filter over the joint angles of an articulated object: x = [q, q_dot, lengths],
// a constant-velocity model for the joints (white acceleration noise), the unknown link lengths
// constant (a little process noise keeps them adaptable). Measurements are 2-D feature positions,
// each with its own 2x2 covariance; since R is block diagonal they are applied one feature at a
// time, all linearised at the prediction (the same result as one stacked update), each in Joseph
// form, which keeps P symmetric and positive. Joint limits clamp the estimate. Fixed-capacity
// Eigen storage: no allocation.
#include <Eigen/Core>

#include "estimation/articulated_tracking/arm_model.hpp"

namespace robot::articulated {

using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxState, 1>;
using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxState, kMaxState>;
using MeasurementJacobian = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxState>;

struct JointEkfParams {
  double accel_noise_radps2 = 4.0;       // joint acceleration, 1 sigma
  double length_noise_mps = 0.002;       // random walk of an unknown length, m per sqrt(s)
  double gate_chi2 = 25.0;               // a feature whose innovation is further than this is not used
};

class JointEkf {
 public:
  // joints: DOF; lengths: how many link lengths are estimated.
  void configure(int joints, int lengths, const JointEkfParams& p, const double* min_rad, const double* max_rad);
  void reset(const StateVector& x, const StateMatrix& P);
  void predict(double dt_s);
  // Starts a measurement update at the current prediction (where every feature is linearised).
  void begin_update() { x_prior_ = x_; }
  // One feature: z measured, h predicted at the prior, H = dh/dx at the prior, R its covariance.
  // Returns false (and leaves the state) if the innovation fails the gate.
  bool update(const Eigen::Vector2d& z, const Eigen::Vector2d& h_prior, const MeasurementJacobian& H, const Eigen::Matrix2d& R,
              double* chi2_out = nullptr);
  // Clamps the joints to their limits (a joint at a limit keeps no velocity into it).
  void apply_limits();

  int size() const { return n_; }
  int joints() const { return nj_; }
  int lengths() const { return nl_; }
  const StateVector& x() const { return x_; }
  const StateMatrix& P() const { return P_; }
  StateVector& x_mutable() { return x_; }

 private:
  JointEkfParams p_;
  int nj_ = 0, nl_ = 0, n_ = 0;
  StateVector x_, x_prior_;
  StateMatrix P_, F_, Q_, I_KH_;
  double min_[kMaxJoints] = {}, max_[kMaxJoints] = {};
};

}  // namespace robot::articulated
