#include "app/robotd/trajectory_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/report/canvas.hpp"
#include "app/report/plot_frame.hpp"

namespace robot::app {

namespace {
constexpr Rgb kPlanned{150, 150, 150};
constexpr Rgb kOdom{40, 90, 200};
constexpr Rgb kTruth{220, 60, 40};
constexpr Rgb kInk{30, 30, 30};
}  // namespace

bool write_trajectory_plot(const std::string& path, const RobotConfig& cfg, const TrajectoryLog& log, std::string* error) {
  PlotFrame f;
  f.grow(cfg.sim.base.start.x_m, cfg.sim.base.start.y_m);
  for (const auto& w : cfg.waypoints) f.grow(w.x_m, w.y_m);
  for (std::size_t i = 0; i < log.size(); ++i) {
    const TrajectorySample& s = log.at(i);
    f.grow(s.odom_x_m, s.odom_y_m);
    if (s.has_truth) f.grow(s.true_x_m, s.true_y_m);
  }
  const int W = 900, H = 760;
  Canvas c(W, H);
  f.draw_axes(c, "robotd " + cfg.scenario + ": " + cfg.robot_name);

  double lx = cfg.sim.base.start.x_m, ly = cfg.sim.base.start.y_m;
  for (const auto& w : cfg.waypoints) {
    c.line(f.px(lx), f.py(ly), f.px(w.x_m), f.py(w.y_m), kPlanned, 2, 8);
    c.ring(f.px(w.x_m), f.py(w.y_m), 6, kPlanned);
    lx = w.x_m;
    ly = w.y_m;
  }
  for (std::size_t i = 1; i < log.size(); ++i) {
    const TrajectorySample& a = log.at(i - 1);
    const TrajectorySample& b = log.at(i);
    c.line(f.px(a.odom_x_m), f.py(a.odom_y_m), f.px(b.odom_x_m), f.py(b.odom_y_m), kOdom, 2);
    if (a.has_truth && b.has_truth) c.line(f.px(a.true_x_m), f.py(a.true_y_m), f.px(b.true_x_m), f.py(b.true_y_m), kTruth, 2);
  }
  c.dot(f.px(cfg.sim.base.start.x_m), f.py(cfg.sim.base.start.y_m), 5, kInk);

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
