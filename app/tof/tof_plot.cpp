#include "app/tof/tof_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/report/canvas.hpp"
#include "app/report/plot_frame.hpp"

namespace robot::app {

namespace {
constexpr Rgb kTruth{30, 30, 30};
constexpr Rgb kCamera{220, 60, 40};
constexpr Rgb kFused{40, 90, 200};
constexpr Rgb kEllipse{120, 160, 230};
constexpr Rgb kInvalid{240, 170, 0};
constexpr double kEllipseSigma = 3.0;
}  // namespace

bool write_tof_plot(const std::string& path, const std::string& title, const TofRunResult& r, std::string* error) {
  PlotFrame f;
  for (const TrackPoint& p : r.track) {
    f.grow(p.truth.x_m, p.truth.y_m);
    f.grow(p.camera.x_m, p.camera.y_m);
    f.grow(p.fused.x_m, p.fused.y_m);
  }
  const int W = 900, H = 760;
  Canvas c(W, H);
  f.draw_axes(c, title, 0.3);
  auto track = [&](tof::PlanarPose TrackPoint::*which, Rgb colour) {
    for (std::size_t i = 1; i < r.track.size(); ++i) {
      const tof::PlanarPose& a = r.track[i - 1].*which;
      const tof::PlanarPose& b = r.track[i].*which;
      c.line(f.px(a.x_m), f.py(a.y_m), f.px(b.x_m), f.py(b.y_m), colour, 2);
    }
  };
  // Position covariance ellipses every 2 s (25 frames at the SR3000's rate x 2).
  for (std::size_t i = 0; i < r.track.size(); i += 50) {
    const TrackPoint& p = r.track[i];
    // Principal axes of the 2 x 2 position covariance, in closed form.
    const double a = p.fused_cov(0, 0), b = p.fused_cov(0, 1), d = p.fused_cov(1, 1);
    const double mid = 0.5 * (a + d), rad = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    const double s1 = kEllipseSigma * std::sqrt(std::max(0.0, mid + rad)), s2 = kEllipseSigma * std::sqrt(std::max(0.0, mid - rad));
    const double th = 0.5 * std::atan2(2 * b, a - d);
    double prev_x = 0, prev_y = 0;
    for (int k = 0; k <= 48; ++k) {
      const double t = 2 * M_PI * k / 48;
      const double ex = s1 * std::cos(t), ey = s2 * std::sin(t);
      const double x = p.fused.x_m + ex * std::cos(th) - ey * std::sin(th), y = p.fused.y_m + ex * std::sin(th) + ey * std::cos(th);
      if (k > 0) c.line(f.px(prev_x), f.py(prev_y), f.px(x), f.py(y), kEllipse, 1);
      prev_x = x;
      prev_y = y;
    }
  }
  track(&TrackPoint::truth, kTruth);
  track(&TrackPoint::camera, kCamera);
  track(&TrackPoint::fused, kFused);
  for (const TrackPoint& p : r.track)
    if (!p.registration_valid) c.dot(f.px(p.camera.x_m), f.py(p.camera.y_m), 2, kInvalid);

  const int ly0 = 36;
  int x = W - 520;
  auto legend = [&](Rgb colour, const char* text) {
    c.line(x, ly0 + 3, x + 24, ly0 + 3, colour, 2);
    c.text(x + 30, ly0, text, kTruth);
    x += 36 + Canvas::text_width(text);
  };
  legend(kTruth, "true");
  char cam[64], fused[64];
  std::snprintf(cam, sizeof cam, "camera only (ATE %.3f m)", r.camera_only.ate_m);
  std::snprintf(fused, sizeof fused, "fused (ATE %.3f m)", r.fused.ate_m);
  legend(kCamera, cam);
  legend(kFused, fused);
  c.dot(W - 200, H - 20, 3, kInvalid);
  c.text(W - 190, H - 23, "invalid registration", kTruth);
  c.ring(60, H - 20, 6, kEllipse);
  c.text(70, H - 23, "3-sigma position ellipses, every 2 s", kTruth);
  return write_png(path, c, error);
}

}  // namespace robot::app
