#pragma once
// Differential-drive kinematics: body velocity (v, omega) <-> wheel angular rates.

namespace robot::control {

struct BodyVelocity {
  double linear_mps = 0;
  double angular_radps = 0;
};

struct WheelRates {
  double left_radps = 0;
  double right_radps = 0;
};

class DiffDriveKinematics {
 public:
  DiffDriveKinematics() = default;
  DiffDriveKinematics(double wheel_radius_m, double wheel_separation_m, double max_wheel_rate_radps)
      : radius_(wheel_radius_m), separation_(wheel_separation_m), max_rate_(max_wheel_rate_radps) {}

  WheelRates to_wheels(const BodyVelocity& b) const {
    return {(b.linear_mps - 0.5 * separation_ * b.angular_radps) / radius_,
            (b.linear_mps + 0.5 * separation_ * b.angular_radps) / radius_};
  }
  BodyVelocity to_body(const WheelRates& w) const {
    return {0.5 * radius_ * (w.left_radps + w.right_radps), radius_ * (w.right_radps - w.left_radps) / separation_};
  }
  // Scales both wheels by the same factor when one exceeds the limit, so the path curvature
  // (the direction the robot turns) is kept; returns true if it had to scale.
  bool saturate(WheelRates& w) const;

  double wheel_radius_m() const { return radius_; }
  double wheel_separation_m() const { return separation_; }
  double max_wheel_rate_radps() const { return max_rate_; }

 private:
  double radius_ = 0.1;
  double separation_ = 0.5;
  double max_rate_ = 20.0;
};

}  // namespace robot::control
