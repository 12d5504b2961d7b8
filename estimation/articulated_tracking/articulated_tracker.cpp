#include "estimation/articulated_tracking/articulated_tracker.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace robot::articulated {

void ArticulatedTracker::configure(const ArmModel& model, const TrackerParams& p) {
  if (const std::string err = model.check(); !err.empty()) throw std::invalid_argument("arm model: " + err);
  model_ = model;
  p_ = p;
  p_.templates.template_px = p.ssd.template_px;
  kin_.configure(model_);
  templates_.configure(model_, p_.templates);
  ssd_.configure(p_.ssd);
  int unknown = 0;
  for (int l = 0; l < model_.link_count(); ++l)
    length_index_[static_cast<std::size_t>(l)] = model_.links[static_cast<std::size_t>(l)].length_known ? -1 : 2 * model_.joint_count() + unknown++;
  double lo[kMaxJoints], hi[kMaxJoints];
  for (int j = 0; j < model_.joint_count(); ++j) {
    lo[j] = model_.joints[static_cast<std::size_t>(j)].min_rad;
    hi[j] = model_.joints[static_cast<std::size_t>(j)].max_rad;
  }
  ekf_.configure(model_.joint_count(), unknown, p_.ekf, lo, hi);
  obs_.assign(model_.features.size(), FeatureObservation{});
  double zero[kMaxJoints] = {};
  reset(zero, nullptr, 0);
}

void ArticulatedTracker::reset(const double* q0, const double* lengths, std::int64_t t_ns) {
  const int nj = model_.joint_count(), n = ekf_.size();
  StateVector x = StateVector::Zero(n);
  StateMatrix P = StateMatrix::Zero(n, n);
  for (int j = 0; j < nj; ++j) {
    x(j) = q0[j];
    P(j, j) = p_.initial_sigma_rad * p_.initial_sigma_rad;
    P(nj + j, nj + j) = p_.initial_rate_sigma_radps * p_.initial_rate_sigma_radps;
  }
  for (int l = 0; l < model_.link_count(); ++l) {
    const int i = length_index_[static_cast<std::size_t>(l)];
    const double L = lengths ? lengths[l] : model_.links[static_cast<std::size_t>(l)].length_m;
    if (lengths) model_.links[static_cast<std::size_t>(l)].length_m = L;  // known lengths take the given value
    if (i < 0) continue;
    x(i) = L;
    const double s = p_.initial_length_sigma_fraction * L;
    P(i, i) = s * s;
  }
  ekf_.reset(x, P);
  last_t_ns_ = t_ns;
  fill_estimate(t_ns);
}

void ArticulatedTracker::current(double* q, double* lengths) const {
  const StateVector& x = ekf_.x();
  for (int j = 0; j < model_.joint_count(); ++j) q[j] = x(j);
  for (int l = 0; l < model_.link_count(); ++l) {
    const int i = length_index_[static_cast<std::size_t>(l)];
    lengths[l] = i < 0 ? model_.links[static_cast<std::size_t>(l)].length_m : x(i);
  }
}

const ArmEstimate& ArticulatedTracker::step(const std::uint8_t* image, int stride, std::int64_t t_ns) {
  ekf_.predict(1e-9 * static_cast<double>(t_ns - last_t_ns_));
  last_t_ns_ = t_ns;
  double q[kMaxJoints] = {}, L[kMaxLinks] = {};
  current(q, L);
  kin_.update(q, L);
  templates_.render(kin_, q, L);

  const int nj = model_.joint_count(), n = ekf_.size();
  const render::CameraIntrinsics& k = model_.camera;
  const render::CameraModel& cam = templates_.renderer().camera();
  const int default_radius = (p_.ssd.search_px - 1) / 2, max_radius = (p_.ssd.max_search_px - 1) / 2;
  ekf_.begin_update();
  PixelJointJacobian dq;
  PixelLengthJacobian dl;
  MeasurementJacobian H(2, n);
  for (int f = 0; f < model_.feature_count(); ++f) {
    FeatureObservation& o = obs_[static_cast<std::size_t>(f)];
    o = FeatureObservation{};
    const FeatureView& v = templates_.view(f);
    o.on_screen = v.on_screen;
    o.visible = v.visible;
    o.self_occluded = v.self_occluded;
    o.predicted_px = v.pixel;
    if (!v.visible) continue;
    Eigen::Vector2d h;
    if (!kin_.project_feature(f, h, &dq, &dl)) continue;
    H.setZero();
    H.leftCols(nj) = dq.leftCols(nj);
    for (int l = 0; l < model_.link_count(); ++l) {
      const int i = length_index_[static_cast<std::size_t>(l)];
      if (i >= 0) H.col(i) = dl.col(l);
    }
    // The window covers the prediction's uncertainty (at least the default size).
    o.predicted_covariance = H * ekf_.P() * H.transpose();
    const double big = std::sqrt(std::max(o.predicted_covariance(0, 0), o.predicted_covariance(1, 1)));
    const int radius = std::clamp(static_cast<int>(std::ceil(p_.search_sigmas * big)) + 1, default_radius, max_radius);
    const SsdMatch m = ssd_.search(templates_.template_of(f), templates_.mask_of(f), image, k.width, k.height, stride, v.cx,
                                   v.cy, radius);
    o.residual_ratio = m.residual_ratio;
    if (!m.found) continue;
    o.measured = true;
    o.occluded = m.occluded;
    o.covariance = m.covariance;
    o.measured_px = v.pixel + m.displacement;
    // The filter works in the ideal pinhole image: undistort the measurement (the covariance is
    // kept; calibration-sized distortion barely scales it).
    Eigen::Vector2d z = o.measured_px;
    if (k.has_distortion()) {
      const Eigen::Vector3d r = cam.ray(o.measured_px);
      z = {k.fx * r.x() + k.cx, k.fy * r.y() + k.cy};
    }
    o.used = ekf_.update(z, h, H, m.covariance);
  }
  ekf_.apply_limits();
  fill_estimate(t_ns);
  return est_;
}

void ArticulatedTracker::fill_estimate(std::int64_t t_ns) {
  const StateVector& x = ekf_.x();
  const StateMatrix& P = ekf_.P();
  const int nj = model_.joint_count();
  est_ = ArmEstimate{};
  est_.timestamp_ns = t_ns;
  est_.joints = nj;
  est_.links = model_.link_count();
  for (int j = 0; j < nj; ++j) {
    est_.q_rad[static_cast<std::size_t>(j)] = x(j);
    est_.rate_radps[static_cast<std::size_t>(j)] = x(nj + j);
    est_.q_sigma_rad[static_cast<std::size_t>(j)] = std::sqrt(std::max(0.0, P(j, j)));
  }
  for (int l = 0; l < model_.link_count(); ++l) {
    const int i = length_index_[static_cast<std::size_t>(l)];
    est_.length_m[static_cast<std::size_t>(l)] = i < 0 ? model_.links[static_cast<std::size_t>(l)].length_m : x(i);
    est_.length_sigma_m[static_cast<std::size_t>(l)] = i < 0 ? 0.0 : std::sqrt(std::max(0.0, P(i, i)));
  }
  for (const FeatureObservation& o : obs_) {
    est_.on_screen += o.on_screen;
    est_.visible += o.visible;
    est_.self_occluded += o.self_occluded;
    est_.measured += o.measured;
    est_.occluded += o.measured && o.occluded;
    est_.used += o.used;
  }
  est_.healthy = est_.used >= std::max(p_.min_features, nj) && x.allFinite() && P.allFinite();
}

}  // namespace robot::articulated
