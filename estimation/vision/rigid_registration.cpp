#include "estimation/vision/rigid_registration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace robot::vision {

const char* to_string(RegistrationStatus s) {
  switch (s) {
    case RegistrationStatus::Ok: return "ok";
    case RegistrationStatus::TooFewPairs: return "too_few_pairs";
    case RegistrationStatus::TooFewInliers: return "too_few_inliers";
    case RegistrationStatus::LowInlierRatio: return "low_inlier_ratio";
    case RegistrationStatus::Collinear: return "collinear";
    case RegistrationStatus::LargeResidual: return "large_residual";
  }
  return "unknown";
}

bool rigid_transform_svd(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                         std::span<const std::uint16_t> indices, Eigen::Isometry3d& T, std::span<const double> weights) noexcept {
  const std::size_t n = indices.empty() ? std::min(src.size(), dst.size()) : indices.size();
  if (n < 3) return false;
  auto at = [&](std::size_t k) { return indices.empty() ? k : static_cast<std::size_t>(indices[k]); };
  auto w = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  double wsum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double wk = w(at(k));
    ms += wk * src[at(k)];
    md += wk * dst[at(k)];
    wsum += wk;
  }
  if (!(wsum > 0)) return false;
  ms /= wsum;
  md /= wsum;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) H += w(at(k)) * (src[at(k)] - ms) * (dst[at(k)] - md).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(1) > 1e-12 * std::max(1.0, sv(0)))) return false;  // points on a line (or one point)
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  // A reflection is the least-squares answer for planar or noisy sets; force a rotation.
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = md - R * ms;
  return std::isfinite(T.translation().squaredNorm()) && std::isfinite(R.sum());
}

void RansacRigid::configure(std::size_t max_pairs, const RansacParams& p) {
  p_ = p;
  current_.assign(max_pairs, 0);
  best_.assign(max_pairs, 0);
  weights_.assign(max_pairs, 1.0);
  threshold2_.assign(max_pairs, p.inlier_threshold_m * p.inlier_threshold_m);
}

int RansacRigid::count_inliers(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                               const Eigen::Isometry3d& T, std::vector<std::uint16_t>& out, std::size_t& n) const noexcept {
  n = 0;
  for (std::size_t i = 0; i < src.size(); ++i)
    if ((T * src[i] - dst[i]).squaredNorm() < threshold2_[i]) out[n++] = static_cast<std::uint16_t>(i);
  return static_cast<int>(n);
}

RigidRegistration RansacRigid::estimate(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                                        std::span<const double> sigma_m) noexcept {
  RigidRegistration r;
  const std::size_t n = std::min({src.size(), dst.size(), best_.size()});
  src = src.first(n);
  dst = dst.first(n);
  const bool weighted = sigma_m.size() >= n;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = weighted && sigma_m[i] > 0 ? sigma_m[i] : p_.inlier_threshold_m / 3.0;
    weights_[i] = weighted ? 1.0 / (s * s) : 1.0;
    const double t = std::max(p_.inlier_threshold_m, 3.0 * s);
    threshold2_[i] = t * t;
  }
  const std::span<const double> w(weights_.data(), n);
  r.pairs = static_cast<int>(n);
  n_best_ = 0;
  if (n < static_cast<std::size_t>(std::max(3, p_.min_inliers))) {
    r.status = RegistrationStatus::TooFewPairs;
    return r;
  }
  std::uint64_t state = p_.seed ^ (0x9E3779B97F4A7C15ULL * (n + 1));
  auto next = [&]() {  // xorshift64*: the same pairs give the same answer, run after run
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return (state * 0x2545F4914F6CDD1DULL) >> 11;
  };
  int iterations = p_.max_iterations;
  Eigen::Isometry3d best_T = Eigen::Isometry3d::Identity();
  int it = 0;
  for (; it < iterations; ++it) {
    std::uint16_t sample[3];
    sample[0] = static_cast<std::uint16_t>(next() % n);
    do sample[1] = static_cast<std::uint16_t>(next() % n); while (sample[1] == sample[0]);
    do sample[2] = static_cast<std::uint16_t>(next() % n); while (sample[2] == sample[0] || sample[2] == sample[1]);
    // A sample whose points (on either side) nearly lie on a line fixes no rotation.
    const Eigen::Vector3d e1 = src[sample[1]] - src[sample[0]], e2 = src[sample[2]] - src[sample[0]];
    if (e1.cross(e2).norm() < 1e-4) continue;
    Eigen::Isometry3d T;
    if (!rigid_transform_svd(src, dst, std::span<const std::uint16_t>(sample, 3), T)) continue;
    const int k = count_inliers(src, dst, T, current_, n_current_);
    if (k > static_cast<int>(n_best_)) {
      std::swap(current_, best_);
      n_best_ = n_current_;
      best_T = T;
      // Adaptive stop: iterations enough to draw one all-inlier sample with the given confidence.
      const double share = static_cast<double>(k) / static_cast<double>(n);
      const double p_fail = 1.0 - share * share * share;
      if (p_fail <= 1e-12) {
        iterations = it + 1;
      } else {
        const double need = std::log(1.0 - p_.confidence) / std::log(p_fail);
        iterations = std::min(p_.max_iterations, static_cast<int>(std::ceil(need)) + 1);
      }
    }
  }
  r.iterations = it;
  // Refit on the inliers, then once more on the inliers of the refit.
  for (int pass = 0; pass < 2 && n_best_ >= 3; ++pass) {
    Eigen::Isometry3d T;
    if (!rigid_transform_svd(src, dst, std::span<const std::uint16_t>(best_.data(), n_best_), T, w)) break;
    best_T = T;
    count_inliers(src, dst, best_T, best_, n_best_);
  }
  r.transform = best_T;
  r.inliers = static_cast<int>(n_best_);
  r.inlier_ratio = static_cast<double>(n_best_) / static_cast<double>(n);
  double sum2 = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n_best_; ++k) {
    sum2 += (best_T * src[best_[k]] - dst[best_[k]]).squaredNorm();
    mean += dst[best_[k]];
  }
  if (n_best_ > 0) {
    r.rms_m = std::sqrt(sum2 / static_cast<double>(n_best_));
    mean /= static_cast<double>(n_best_);
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < n_best_; ++k) C += (dst[best_[k]] - mean) * (dst[best_[k]] - mean).transpose();
    C /= static_cast<double>(n_best_);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C, Eigen::EigenvaluesOnly);
    r.spread_m = std::sqrt(std::max(0.0, es.eigenvalues()(1)));  // ascending: (1) is the middle one
  }
  if (r.inliers < p_.min_inliers) r.status = RegistrationStatus::TooFewInliers;
  else if (r.inlier_ratio < p_.min_inlier_ratio) r.status = RegistrationStatus::LowInlierRatio;
  else if (r.spread_m < p_.min_spread_m) r.status = RegistrationStatus::Collinear;
  else if (r.rms_m > p_.max_rms_m) r.status = RegistrationStatus::LargeResidual;
  else r.status = RegistrationStatus::Ok;
  return r;
}

}  // namespace robot::vision
