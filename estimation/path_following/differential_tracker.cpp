#include "estimation/path_following/differential_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace robot::path_following {

const char* to_string(TrackStatus s) noexcept {
  switch (s) {
    case TrackStatus::Tracked: return "tracked";
    case TrackStatus::OutOfImage: return "out_of_image";
    case TrackStatus::IllConditioned: return "ill_conditioned";
    case TrackStatus::NotConverged: return "not_converged";
    case TrackStatus::BadWarp: return "bad_warp";
    case TrackStatus::AppearanceDrift: return "appearance_drift";
  }
  return "?";
}

void DifferentialTracker::configure(const TrackerParams& p) {
  if (p.patch_size < 5 || p.patch_size > PatchTemplate::kMaxPatch || p.patch_size % 2 == 0)
    throw std::invalid_argument("DifferentialTracker: patch_size must be odd, 5 to 21");
  if (p.levels < 1 || p.levels > PatchTemplate::kMaxLevels) throw std::invalid_argument("DifferentialTracker: levels 1 to 6");
  p_ = p;
  half_ = p.patch_size / 2;
  n_ = p.patch_size * p.patch_size;
}

bool DifferentialTracker::patch_inside(const ImagePyramid& im, int level, float cx, float cy, float s) const noexcept {
  const float r = s * static_cast<float>(half_);
  return cx - r >= 0 && cy - r >= 0 && cx + r < static_cast<float>(im.width(level) - 1) &&
         cy + r < static_cast<float>(im.height(level) - 1);
}

bool DifferentialTracker::make_template(const ImagePyramid& ref, float x, float y, PatchTemplate& t) const noexcept {
  t.x = x;
  t.y = y;
  t.levels = 0;
  const int levels = std::min(p_.levels, ref.levels());
  for (int l = 0; l < levels; ++l) {
    const float f = 1.0F / static_cast<float>(1 << l);
    const float cx = x * f, cy = y * f;
    if (!patch_inside(ref, l, cx, cy, 1.0F)) break;
    float* v = t.values.data() + static_cast<std::ptrdiff_t>(l) * PatchTemplate::kMaxPatch * PatchTemplate::kMaxPatch;
    double sum = 0, sum2 = 0;
    int k = 0;
    for (int v_ = -half_; v_ <= half_; ++v_)
      for (int u = -half_; u <= half_; ++u, ++k) {
        const float val = sample_value(ref.image(l), cx + static_cast<float>(u), cy + static_cast<float>(v_));
        v[k] = val;
        sum += val;
        sum2 += static_cast<double>(val) * val;
      }
    const double mean = sum / n_;
    t.stddev[static_cast<std::size_t>(l)] = static_cast<float>(std::sqrt(std::max(sum2 / n_ - mean * mean, 1e-6)));
    t.levels = static_cast<std::int8_t>(l + 1);
  }
  return t.levels > 0;
}

TrackResult DifferentialTracker::track(const ImagePyramid& cur, const PatchTemplate& t, const WarpState& guess) const noexcept {
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  TrackResult res;
  res.warp = guess;
  if (t.levels <= 0) {
    res.status = TrackStatus::OutOfImage;
    return res;
  }
  // Start on the coarsest level where both the template and the guessed patch fit.
  int top = std::min<int>(t.levels, cur.levels()) - 1;
  while (top > 0 && !patch_inside(cur, top, guess.x / static_cast<float>(1 << top), guess.y / static_cast<float>(1 << top), guess.scale))
    --top;
  double cx = guess.x / static_cast<double>(1 << top), cy = guess.y / static_cast<double>(1 << top);
  double s = guess.scale, g = p_.estimate_contrast ? guess.gain : 1.0, b = p_.estimate_contrast ? guess.bias : 0.0;
  const bool est_s = p_.estimate_scale, est_c = p_.estimate_contrast;
  double last_ss = 0;
  Eigen::Matrix2d h_xy = Eigen::Matrix2d::Identity();
  for (int l = top; l >= 0; --l) {
    if (l != top) {
      cx *= 2;
      cy *= 2;
    }
    const float* tv = t.values.data() + static_cast<std::ptrdiff_t>(l) * PatchTemplate::kMaxPatch * PatchTemplate::kMaxPatch;
    bool converged = false;
    // A coarse level that fails (leaves the image, loses conditioning, an implausible warp) is
    // abandoned: the next finer level starts from where this one started.
    const double l_cx = cx, l_cy = cy, l_s = s, l_g = g, l_b = b;
    auto abandon = [&]() {
      cx = l_cx; cy = l_cy; s = l_s; g = l_g; b = l_b;
    };
    for (int it = 0; it < p_.max_iterations; ++it) {
      ++res.iterations;
      if (!patch_inside(cur, l, static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(s))) {
        if (l > 0) { abandon(); break; }
        res.status = TrackStatus::OutOfImage;
        res.warp = {static_cast<float>(cx * (1 << l)), static_cast<float>(cy * (1 << l)), static_cast<float>(s),
                    static_cast<float>(g), static_cast<float>(b)};
        return res;
      }
      Mat5 H = Mat5::Zero();
      Vec5 rhs = Vec5::Zero();
      double ss = 0;
      int k = 0;
      for (int v = -half_; v <= half_; ++v) {
        const double wy = cy + s * v;
        for (int u = -half_; u <= half_; ++u, ++k) {
          const double wx = cx + s * u;
          const PyramidSample smp = sample_bilinear(cur, l, static_cast<float>(wx), static_cast<float>(wy));
          const double T = tv[k];
          const double r = smp.value - g * T - b;
          Vec5 J;
          J << smp.gx, smp.gy, smp.gx * u + smp.gy * v, -T, -1.0;
          H.selfadjointView<Eigen::Upper>().rankUpdate(J);
          rhs += J * r;
          ss += r * r;
        }
      }
      H = H.selfadjointView<Eigen::Upper>();
      last_ss = ss;
      h_xy = H.topLeftCorner<2, 2>();
      // Parameters held fixed: their rows and columns become the identity, their step zero.
      if (!est_s) {
        H.row(2).setZero(); H.col(2).setZero(); H(2, 2) = 1; rhs(2) = 0;
      }
      if (!est_c) {
        for (int i = 3; i < 5; ++i) { H.row(i).setZero(); H.col(i).setZero(); H(i, i) = 1; rhs(i) = 0; }
      }
      const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(h_xy, Eigen::EigenvaluesOnly).eigenvalues()(0) / n_;
      if (!(min_eig >= p_.min_eigenvalue * g * g)) {  // the gradients dim with the light
        if (l > 0) { abandon(); break; }
        res.status = TrackStatus::IllConditioned;
        res.warp = {static_cast<float>(cx * (1 << l)), static_cast<float>(cy * (1 << l)), static_cast<float>(s),
                    static_cast<float>(g), static_cast<float>(b)};
        return res;
      }
      const Eigen::LDLT<Mat5> ldlt(H);
      if (ldlt.info() != Eigen::Success) {
        res.status = TrackStatus::IllConditioned;
        return res;
      }
      const Vec5 d = -ldlt.solve(rhs);
      if (!d.allFinite()) {
        res.status = TrackStatus::IllConditioned;
        return res;
      }
      cx += d(0);
      cy += d(1);
      s += d(2);
      g += d(3);
      b += d(4);
      if (s < p_.min_scale || s > p_.max_scale || g < p_.min_gain || g > p_.max_gain) {
        if (l > 0) { abandon(); break; }
        res.status = TrackStatus::BadWarp;
        res.warp = {static_cast<float>(cx * (1 << l)), static_cast<float>(cy * (1 << l)), static_cast<float>(s),
                    static_cast<float>(g), static_cast<float>(b)};
        return res;
      }
      if (std::hypot(d(0), d(1)) < p_.min_step_px && std::abs(d(2)) * half_ < p_.min_step_px) {
        converged = true;
        break;
      }
    }
    if (l == 0 && !converged) res.status = TrackStatus::NotConverged;
    else if (l == 0) res.status = TrackStatus::Tracked;
  }
  res.warp = {static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(s), static_cast<float>(g), static_cast<float>(b)};
  // The residual of the last linearisation, against the reference appearance seen through the
  // estimated contrast: relative to the template's own contrast, so textured and flat patches
  // are judged alike.
  const double sigma_t = std::max<double>(t.stddev[0], 1.0);
  res.residual = static_cast<float>(std::sqrt(last_ss / n_) / (std::abs(g) * sigma_t));
  const double var_r = last_ss / std::max(n_ - 5, 1);
  const Eigen::Matrix2d cov = var_r * h_xy.inverse();
  res.covariance = cov.cast<float>();
  if (res.status == TrackStatus::Tracked && res.residual > p_.max_residual) res.status = TrackStatus::AppearanceDrift;
  return res;
}

}  // namespace robot::path_following
