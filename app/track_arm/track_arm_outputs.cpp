#include "app/track_arm/track_arm_outputs.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/report/canvas.hpp"

namespace robot::app {

namespace {
void ellipse(Canvas& c, const Eigen::Vector2d& centre, const Eigen::Matrix2d& cov, Rgb colour) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix2d A = es.eigenvectors() * (2.0 * ev.cwiseSqrt()).asDiagonal();  // 2 sigma
  Eigen::Vector2d prev = centre + A.col(0);
  for (int k = 1; k <= 32; ++k) {
    const double a = 2 * M_PI * k / 32;
    const Eigen::Vector2d p = centre + A * Eigen::Vector2d(std::cos(a), std::sin(a));
    c.line(prev.x(), prev.y(), p.x(), p.y(), colour);
    prev = p;
  }
}
}  // namespace

std::string write_annotated_frame(const std::string& path, const std::uint8_t* image, int width, int height, int stride,
                                  std::span<const articulated::FeatureObservation> obs, const std::string& caption) {
  Canvas c(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t v = image[static_cast<std::ptrdiff_t>(y) * stride + x];
      c.set(x, y, {v, v, v});
    }
  const Rgb predicted{255, 220, 0}, measured{0, 220, 0}, occluded{255, 60, 60}, hidden{90, 140, 255}, rejected{255, 140, 0};
  for (const auto& o : obs) {
    if (!o.on_screen) continue;
    if (o.self_occluded) {
      c.ring(o.predicted_px.x(), o.predicted_px.y(), 2, hidden);
      continue;
    }
    if (!o.visible) continue;
    c.dot(o.predicted_px.x(), o.predicted_px.y(), 1, predicted);
    if (!o.measured) continue;
    const Rgb col = o.occluded ? occluded : (o.used ? measured : rejected);
    c.line(o.predicted_px.x(), o.predicted_px.y(), o.measured_px.x(), o.measured_px.y(), col);
    // An occluded feature's inflated ellipse would cover the picture: a ring marks it instead.
    if (o.occluded) c.ring(o.measured_px.x(), o.measured_px.y(), 4, col);
    else ellipse(c, o.measured_px, o.covariance, col);
  }
  c.fill_rect(0, 0, width - 1, 11, {0, 0, 0});
  c.text(3, 2, caption, {255, 255, 255});
  c.text(3, height - 10, "yellow: predicted  green: measured (2 sigma)  red: occluded  orange: gated  blue: self-occluded", {255, 255, 255});
  std::string err;
  if (!write_png(path, c, &err)) return path + ": " + err;
  return {};
}

std::string write_state_plot(const std::string& path, const std::vector<TrackedFrame>& frames, const std::string& title) {
  if (frames.empty()) return path + ": nothing to plot";
  const std::size_t nq = frames.front().q_rad.size(), nl = frames.front().length_m.size();
  const int panels = static_cast<int>(nq + nl), pw = 1000, ph = 200, top = 30;
  Canvas c(pw, top + panels * ph);
  c.text(10, 8, title, {0, 0, 0}, 2);
  const double t0 = frames.front().t_s, t1 = std::max(frames.back().t_s, t0 + 1e-3);
  for (int p = 0; p < panels; ++p) {
    const bool joint = p < static_cast<int>(nq);
    const std::size_t i = joint ? static_cast<std::size_t>(p) : static_cast<std::size_t>(p) - nq;
    const double scale = joint ? 180.0 / M_PI : 1.0;
    auto val = [&](const TrackedFrame& f) { return scale * (joint ? f.q_rad[i] : f.length_m[i]); };
    auto sig = [&](const TrackedFrame& f) { return scale * (joint ? f.q_sigma_rad[i] : f.length_sigma_m[i]); };
    auto tru = [&](const TrackedFrame& f) { return scale * (joint ? f.truth_rad[i] : f.length_truth_m[i]); };
    double lo = 1e30, hi = -1e30;
    for (const auto& f : frames) {
      lo = std::min({lo, tru(f), val(f) - 2 * sig(f)});
      hi = std::max({hi, tru(f), val(f) + 2 * sig(f)});
    }
    // Keep the band readable: the first frames' wide sigma should not flatten the rest.
    double tlo = 1e30, thi = -1e30;
    for (const auto& f : frames) {
      tlo = std::min(tlo, tru(f));
      thi = std::max(thi, tru(f));
    }
    const double span = std::max(thi - tlo, joint ? 5.0 : 0.05);
    lo = std::max(lo, tlo - 0.5 * span);
    hi = std::min(hi, thi + 0.5 * span);
    const int y0 = top + p * ph + 20, y1 = top + (p + 1) * ph - 20, x0 = 70, x1 = pw - 20;
    auto X = [&](double t) { return x0 + (t - t0) / (t1 - t0) * (x1 - x0); };
    auto Y = [&](double v) { return y1 - (std::clamp(v, lo, hi) - lo) / (hi - lo) * (y1 - y0); };
    c.line(x0, y0, x0, y1, {0, 0, 0});
    c.line(x0, y1, x1, y1, {0, 0, 0});
    char lab[96];
    std::snprintf(lab, sizeof lab, joint ? "joint %zu (deg): estimate, +-2 sigma, truth (black)" : "link %zu length (m): estimate, +-2 sigma, truth (black)", i);
    c.text(x0, y0 - 14, lab, {0, 0, 0});
    std::snprintf(lab, sizeof lab, joint ? "%.0f" : "%.3f", hi);
    c.text(2, y0, lab, {0, 0, 0});
    std::snprintf(lab, sizeof lab, joint ? "%.0f" : "%.3f", lo);
    c.text(2, y1 - 8, lab, {0, 0, 0});
    for (std::size_t k = 1; k < frames.size(); ++k) {
      const TrackedFrame& a = frames[k - 1];
      const TrackedFrame& b = frames[k];
      c.line(X(a.t_s), Y(val(a) + 2 * sig(a)), X(b.t_s), Y(val(b) + 2 * sig(b)), {150, 180, 255});
      c.line(X(a.t_s), Y(val(a) - 2 * sig(a)), X(b.t_s), Y(val(b) - 2 * sig(b)), {150, 180, 255});
      c.line(X(a.t_s), Y(tru(a)), X(b.t_s), Y(tru(b)), {0, 0, 0}, 2);
      c.line(X(a.t_s), Y(val(a)), X(b.t_s), Y(val(b)), {30, 60, 220});
      if (b.occluded > 0) c.fill_rect(static_cast<int>(X(b.t_s)), y1 + 2, static_cast<int>(X(b.t_s)) + 1, y1 + 5, {255, 60, 60});
    }
  }
  std::string err;
  if (!write_png(path, c, &err)) return path + ": " + err;
  return {};
}

}  // namespace robot::app
