#pragma once
// Model-based tracking of an articulated object from monocular grey images: predict the joint
// state (JointEkf), render the model there and cut each visible feature's template
// (TemplateRenderer), find each one by SSD search around its prediction (SsdSearch, covariance
// from the SSD surface, external occlusion flagged and down-weighted), and update the filter with
// the features' positions through forward kinematics and the camera (analytic Jacobians,
// ArmKinematics). Unknown link lengths are part of the state. configure() allocates; reset() and
// step() do not.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/articulated_tracking/arm_kinematics.hpp"
#include "estimation/articulated_tracking/joint_ekf.hpp"
#include "estimation/articulated_tracking/ssd_search.hpp"
#include "estimation/articulated_tracking/template_renderer.hpp"

namespace robot::articulated {

struct TrackerParams {
  SsdParams ssd;
  TemplateParams templates;
  JointEkfParams ekf;
  double initial_sigma_rad = 0.09;          // joint angles at reset, 1 sigma
  double initial_rate_sigma_radps = 0.5;
  double initial_length_sigma_fraction = 0.3;  // unknown lengths, of the model's value
  double search_sigmas = 3.0;               // the window reaches this many predicted sigmas (at least ssd.search_px)
  int min_features = 3;                     // fewer used features: the estimate is not healthy
};

struct FeatureObservation {
  bool on_screen = false, visible = false, self_occluded = false;
  bool measured = false;   // the SSD search found a minimum
  bool occluded = false;   // flat surface or high minimum: hidden by something else
  bool used = false;       // passed the gate and updated the filter
  Eigen::Vector2d predicted_px = Eigen::Vector2d::Zero(), measured_px = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of the measurement, px^2
  Eigen::Matrix2d predicted_covariance = Eigen::Matrix2d::Zero();  // H P H', px^2
  double residual_ratio = 0;
};

struct ArmEstimate {
  std::int64_t timestamp_ns = 0;
  int joints = 0, links = 0;
  std::array<double, kMaxJoints> q_rad{}, q_sigma_rad{}, rate_radps{};
  std::array<double, kMaxLinks> length_m{}, length_sigma_m{};  // sigma 0 for known lengths
  int on_screen = 0, visible = 0, self_occluded = 0, measured = 0, occluded = 0, used = 0;
  bool healthy = false;
};

class ArticulatedTracker {
 public:
  // Copies the model. Throws std::invalid_argument if model.check() finds a problem.
  void configure(const ArmModel& model, const TrackerParams& p);
  // Starts at joint angles q0 (zero rates) and the given link lengths (the model's when null).
  void reset(const double* q0, const double* lengths, std::int64_t t_ns);
  // One grey image (8-bit, width x height of the model's camera) taken at t_ns.
  const ArmEstimate& step(const std::uint8_t* image, int stride_bytes, std::int64_t t_ns);

  const ArmEstimate& estimate() const { return est_; }
  std::span<const FeatureObservation> observations() const { return {obs_.data(), obs_.size()}; }
  const ArmModel& model() const { return model_; }
  const JointEkf& filter() const { return ekf_; }
  const TemplateRenderer& templates() const { return templates_; }
  // State index of link l's length, or -1 if that length is known.
  int length_state(int l) const { return length_index_[static_cast<std::size_t>(l)]; }

 private:
  void fill_estimate(std::int64_t t_ns);
  void current(double* q, double* lengths) const;

  ArmModel model_;
  TrackerParams p_;
  ArmKinematics kin_;
  TemplateRenderer templates_;
  SsdSearch ssd_;
  JointEkf ekf_;
  std::vector<FeatureObservation> obs_;
  std::array<int, kMaxLinks> length_index_{};
  ArmEstimate est_;
  std::int64_t last_t_ns_ = 0;
};

}  // namespace robot::articulated
