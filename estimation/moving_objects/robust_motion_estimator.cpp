#include "estimation/moving_objects/robust_motion_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace robot::moving_objects {

const char* to_string(RobustMethod m) {
  switch (m) {
    case RobustMethod::None: return "least_squares";
    case RobustMethod::TwoPass: return "two_pass";
    case RobustMethod::Ransac: return "ransac";
    case RobustMethod::Lmeds: return "lmeds";
  }
  return "?";
}

void RobustMotionEstimator::configure(const RobustMotionParams& p, int max_points) {
  p_ = p;
  const auto n = static_cast<std::size_t>(std::max(max_points, 4));
  all_.resize(n);
  for (std::size_t i = 0; i < n; ++i) all_[i] = static_cast<std::int32_t>(i);
  inl_.reserve(n);
  prev_inl_.reserve(n);
  err_.resize(n);
  scratch_.resize(n);
  reset();
}

void RobustMotionEstimator::reset() { rng_ = p_.seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL; }

std::uint64_t RobustMotionEstimator::next() noexcept {  // splitmix64
  std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

int RobustMotionEstimator::select(std::span<const Point2f> a, std::span<const Point2f> b, const Eigen::Matrix3d& H, double thr2) noexcept {
  inl_.clear();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (transfer_error_sq(H, a[i], b[i]) < thr2) inl_.push_back(static_cast<std::int32_t>(i));
  return static_cast<int>(inl_.size());
}

bool RobustMotionEstimator::draw_sample(std::span<const Point2f> a, int n, std::int32_t* out) noexcept {
  const int s = minimal_sample(p_.model);
  for (int k = 0; k < s; ++k) {
    for (int tries = 0;; ++tries) {
      const auto c = static_cast<std::int32_t>(next() % static_cast<std::uint64_t>(n));
      bool dup = false;
      for (int j = 0; j < k; ++j) dup = dup || out[j] == c;
      if (!dup) {
        out[k] = c;
        break;
      }
      if (tries > 50) return false;
    }
  }
  // Reject samples with (nearly) coincident or collinear points: their fit is meaningless.
  for (int i = 0; i < s; ++i)
    for (int j = i + 1; j < s; ++j) {
      const Point2f& p = a[static_cast<std::size_t>(out[i])];
      const Point2f& q = a[static_cast<std::size_t>(out[j])];
      if (std::hypot(p.x - q.x, p.y - q.y) < 4.0) return false;
      for (int k = j + 1; k < s; ++k) {
        const Point2f& r = a[static_cast<std::size_t>(out[k])];
        if (s > 3 || p_.model == MotionModel::Affine) {
          const double area = std::abs((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x));
          if (area < 40.0) return false;
        }
      }
    }
  return true;
}

bool RobustMotionEstimator::two_pass(std::span<const Point2f> a, std::span<const Point2f> b, Eigen::Matrix3d& H, int& iterations) noexcept {
  const auto n = a.size();
  std::span<const std::int32_t> idx(all_.data(), n);
  if (!fit_motion(p_.model, a, b, idx, H)) return false;
  iterations = 1;
  prev_inl_.clear();
  for (int pass = 1; pass < std::max(1, p_.passes); ++pass) {
    for (std::size_t i = 0; i < n; ++i) scratch_[i] = transfer_error_sq(H, a[i], b[i]);
    auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(scratch_.begin(), mid, scratch_.begin() + static_cast<std::ptrdiff_t>(n));
    const double thr = std::max(p_.threshold_px, p_.relative_threshold * std::sqrt(*mid));
    if (select(a, b, H, thr * thr) < minimal_sample(p_.model)) return false;
    // The same selection as the last pass: the fit would not move, the selection has converged.
    if (pass > 1 && inl_.size() == prev_inl_.size() && std::equal(inl_.begin(), inl_.end(), prev_inl_.begin())) break;
    prev_inl_.assign(inl_.begin(), inl_.end());
    Eigen::Matrix3d H2;
    if (!fit_motion(p_.model, a, b, inl_, H2)) return false;
    H = H2;
    ++iterations;
  }
  return true;
}

bool RobustMotionEstimator::ransac(std::span<const Point2f> a, std::span<const Point2f> b, Eigen::Matrix3d& H, int& iterations) noexcept {
  const int n = static_cast<int>(a.size()), s = minimal_sample(p_.model);
  const double thr2 = p_.threshold_px * p_.threshold_px;
  int best = -1;
  double best_cost = 1e300;
  Eigen::Matrix3d best_H = Eigen::Matrix3d::Identity();
  std::int32_t sample[4];
  int needed = p_.max_iterations;
  int it = 0;
  for (; it < needed && it < p_.max_iterations; ++it) {
    if (!draw_sample(a, n, sample)) continue;
    Eigen::Matrix3d Hs;
    if (!fit_motion(p_.model, a, b, std::span<const std::int32_t>(sample, static_cast<std::size_t>(s)), Hs)) continue;
    // MSAC scoring (Torr & Zisserman): inliers cost their squared error, outliers the threshold,
    // which ranks hypotheses with equally many inliers by how well they fit them.
    int count = 0;
    double cost = 0;
    for (int i = 0; i < n; ++i) {
      const double e = transfer_error_sq(Hs, a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)]);
      if (e < thr2) {
        ++count;
        cost += e;
      } else {
        cost += thr2;
      }
    }
    if (cost < best_cost) {
      best = count;
      best_cost = cost;
      best_H = Hs;
      const double w = static_cast<double>(count) / n;
      const double denom = std::log(std::max(1e-12, 1.0 - std::pow(w, s)));
      if (denom < 0) needed = std::min(p_.max_iterations, static_cast<int>(std::ceil(std::log(1.0 - p_.confidence) / denom)));
    }
  }
  iterations = it;
  if (best < s) return false;
  H = best_H;
  for (int refit = 0; refit < 2; ++refit) {
    if (select(a, b, H, thr2) < s) break;
    Eigen::Matrix3d H2;
    if (!fit_motion(p_.model, a, b, inl_, H2)) break;
    H = H2;
  }
  // Then the threshold the inliers' own spread calls for: points on a slow mover (a person far
  // away) fall within the fixed threshold but a pixel off, and pull the refit towards themselves.
  for (int refit = 0; refit < 2; ++refit) {
    int m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double e = transfer_error_sq(H, a[i], b[i]);
      if (e < thr2) scratch_[static_cast<std::size_t>(m++)] = e;
    }
    if (m < 2 * s) break;
    auto mid = scratch_.begin() + m / 2;
    std::nth_element(scratch_.begin(), mid, scratch_.begin() + m);
    const double sigma = 1.4826 * std::sqrt(*mid);
    const double thr = std::clamp(3.0 * sigma, p_.min_threshold_px, p_.threshold_px);
    if (select(a, b, H, thr * thr) < 2 * s) break;
    Eigen::Matrix3d H2;
    if (!fit_motion(p_.model, a, b, inl_, H2)) break;
    H = H2;
  }
  return true;
}

bool RobustMotionEstimator::lmeds(std::span<const Point2f> a, std::span<const Point2f> b, Eigen::Matrix3d& H, int& iterations) noexcept {
  const int n = static_cast<int>(a.size()), s = minimal_sample(p_.model);
  double best_med = 1e300;
  Eigen::Matrix3d best_H = Eigen::Matrix3d::Identity();
  std::int32_t sample[4];
  int it = 0;
  for (; it < p_.max_iterations; ++it) {
    if (!draw_sample(a, n, sample)) continue;
    Eigen::Matrix3d Hs;
    if (!fit_motion(p_.model, a, b, std::span<const std::int32_t>(sample, static_cast<std::size_t>(s)), Hs)) continue;
    for (int i = 0; i < n; ++i) scratch_[static_cast<std::size_t>(i)] = transfer_error_sq(Hs, a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)]);
    auto mid = scratch_.begin() + n / 2;
    std::nth_element(scratch_.begin(), mid, scratch_.begin() + n);
    if (*mid < best_med) {
      best_med = *mid;
      best_H = Hs;
    }
  }
  iterations = it;
  if (best_med >= 1e300) return false;
  // Rousseeuw's robust sigma from the least median, with the small-sample correction.
  const double sigma = 1.4826 * (1.0 + 5.0 / std::max(1, n - s)) * std::sqrt(best_med);
  const double thr = std::max(2.5 * sigma, 0.25);
  H = best_H;
  if (select(a, b, H, thr * thr) >= s) {
    Eigen::Matrix3d H2;
    if (fit_motion(p_.model, a, b, inl_, H2)) H = H2;
  }
  return true;
}

MotionEstimate RobustMotionEstimator::estimate(std::span<const Point2f> a, std::span<const Point2f> b, std::span<std::uint8_t> inlier) noexcept {
  MotionEstimate r;
  const std::size_t n = std::min({a.size(), b.size(), all_.size()});
  a = a.first(n);
  b = b.first(n);
  r.matches = static_cast<int>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  bool ok = false;
  if (static_cast<int>(n) >= minimal_sample(p_.model)) {
    switch (p_.method) {
      case RobustMethod::None:
        ok = fit_motion(p_.model, a, b, std::span<const std::int32_t>(all_.data(), n), H);
        r.iterations = 1;
        break;
      case RobustMethod::TwoPass: ok = two_pass(a, b, H, r.iterations); break;
      case RobustMethod::Ransac: ok = ransac(a, b, H, r.iterations); break;
      case RobustMethod::Lmeds: ok = lmeds(a, b, H, r.iterations); break;
    }
  }
  if (!ok) {
    for (auto& f : inlier) f = 0;
    return r;
  }
  r.H = H;
  const double thr = p_.threshold_px;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = transfer_error_sq(H, a[i], b[i]);
    const bool in = e < thr * thr;
    if (i < inlier.size()) inlier[i] = in ? 1 : 0;
    if (in) {
      ++r.inliers;
      sum += e;
    }
  }
  r.rms_transfer_px = r.inliers > 0 ? std::sqrt(sum / r.inliers) : 0.0;
  r.healthy = r.inliers >= p_.min_inliers && r.inliers >= p_.min_inlier_fraction * static_cast<double>(n);
  return r;
}

}  // namespace robot::moving_objects
