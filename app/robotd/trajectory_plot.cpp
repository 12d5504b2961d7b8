#include "app/robotd/trajectory_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/report/canvas.hpp"

namespace robot::app {

namespace {
constexpr Rgb kPlanned{150, 150, 150};
constexpr Rgb kOdom{40, 90, 200};
constexpr Rgb kTruth{220, 60, 40};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kInk{30, 30, 30};
}  // namespace

bool write_trajectory_plot(const std::string& path, const RobotConfig& cfg, const TrajectoryLog& log, std::string* error) {
  double xmin = cfg.sim.base.start.x_m, xmax = xmin, ymin = cfg.sim.base.start.y_m, ymax = ymin;
  auto grow = [&](double x, double y) {
    xmin = std::min(xmin, x); xmax = std::max(xmax, x);
    ymin = std::min(ymin, y); ymax = std::max(ymax, y);
  };
  for (const auto& w : cfg.waypoints) grow(w.x_m, w.y_m);
  for (std::size_t i = 0; i < log.size(); ++i) {
    const TrajectorySample& s = log.at(i);
    grow(s.odom_x_m, s.odom_y_m);
    if (s.has_truth) grow(s.true_x_m, s.true_y_m);
  }
  const double pad = 0.5;
  xmin -= pad; xmax += pad; ymin -= pad; ymax += pad;

  const int W = 900, H = 760, left = 60, right = 20, top = 50, bottom = 60;
  const double scale = std::min((W - left - right) / (xmax - xmin), (H - top - bottom) / (ymax - ymin));
  // REP-103 top view: x to the right, y up.
  auto px = [&](double x) { return left + (x - xmin) * scale; };
  auto py = [&](double y) { return H - bottom - (y - ymin) * scale; };

  Canvas c(W, H);
  char label[64];
  for (double gx = std::ceil(xmin); gx <= xmax; gx += 1.0) {
    c.line(px(gx), py(ymin), px(gx), py(ymax), kGrid);
    std::snprintf(label, sizeof label, "%.0f", std::abs(gx) < 1e-9 ? 0.0 : gx);
    c.text(static_cast<int>(px(gx)) - 3, static_cast<int>(py(ymin)) + 6, label, kInk);
  }
  for (double gy = std::ceil(ymin); gy <= ymax; gy += 1.0) {
    c.line(px(xmin), py(gy), px(xmax), py(gy), kGrid);
    std::snprintf(label, sizeof label, "%.0f", std::abs(gy) < 1e-9 ? 0.0 : gy);
    c.text(static_cast<int>(px(xmin)) - 8 - Canvas::text_width(label), static_cast<int>(py(gy)) - 3, label, kInk);
  }
  c.text(W / 2 - 20, H - 25, "x [m]", kInk);
  c.text(8, top - 20, "y [m]", kInk);

  double lx = cfg.sim.base.start.x_m, ly = cfg.sim.base.start.y_m;
  for (const auto& w : cfg.waypoints) {
    c.line(px(lx), py(ly), px(w.x_m), py(w.y_m), kPlanned, 2, 8);
    c.ring(px(w.x_m), py(w.y_m), 6, kPlanned);
    lx = w.x_m;
    ly = w.y_m;
  }
  for (std::size_t i = 1; i < log.size(); ++i) {
    const TrajectorySample& a = log.at(i - 1);
    const TrajectorySample& b = log.at(i);
    c.line(px(a.odom_x_m), py(a.odom_y_m), px(b.odom_x_m), py(b.odom_y_m), kOdom, 2);
    if (a.has_truth && b.has_truth) c.line(px(a.true_x_m), py(a.true_y_m), px(b.true_x_m), py(b.true_y_m), kTruth, 2);
  }
  c.dot(px(cfg.sim.base.start.x_m), py(cfg.sim.base.start.y_m), 5, kInk);

  std::snprintf(label, sizeof label, "robotd %s: %s", cfg.scenario.c_str(), cfg.robot_name.c_str());
  c.text(left, 12, label, kInk, 2);
  const int ly0 = 36;
  c.line(W - 300, ly0 + 3, W - 270, ly0 + 3, kPlanned, 2, 8);
  c.text(W - 262, ly0, "planned", kInk);
  c.line(W - 200, ly0 + 3, W - 170, ly0 + 3, kOdom, 2);
  c.text(W - 162, ly0, "odometry", kInk);
  c.line(W - 100, ly0 + 3, W - 70, ly0 + 3, kTruth, 2);
  c.text(W - 62, ly0, "true", kInk);
  return write_png(path, c, error);
}

}  // namespace robot::app
