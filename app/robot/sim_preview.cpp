#include "app/robot/sim_preview.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include "app/report/canvas.hpp"

namespace robot::app {

namespace {
constexpr int kTileW = 320, kTileH = 240, kGap = 6, kLabel = 14;
constexpr Rgb kInk{20, 20, 20};

// Grey image (8-bit) scaled into a tile with bilinear filtering.
void blit_grey(Canvas& c, int x0, int y0, const std::uint8_t* px, int w, int h, int stride) {
  const double s = std::min(static_cast<double>(kTileW) / w, static_cast<double>(kTileH) / h);
  const int tw = static_cast<int>(w * s), th = static_cast<int>(h * s);
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) {
      const double sx = std::min(w - 1.001, (x + 0.5) / s - 0.5), sy = std::min(h - 1.001, (y + 0.5) / s - 0.5);
      const int ix = std::max(0, static_cast<int>(sx)), iy = std::max(0, static_cast<int>(sy));
      const double ax = std::clamp(sx - ix, 0.0, 1.0), ay = std::clamp(sy - iy, 0.0, 1.0);
      auto at = [&](int xx, int yy) { return static_cast<double>(px[static_cast<std::ptrdiff_t>(yy) * stride + xx]); };
      const double v = (1 - ay) * ((1 - ax) * at(ix, iy) + ax * at(ix + 1, iy)) + ay * ((1 - ax) * at(ix, iy + 1) + ax * at(ix + 1, iy + 1));
      const auto g = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
      c.set(x0 + x, y0 + y, {g, g, g});
    }
}

Rgb depth_colour(float z, float max_z) {
  if (!std::isfinite(z)) return {0, 0, 0};
  const double t = std::clamp(z / max_z, 0.0F, 1.0F);
  // Near = warm, far = cool.
  return {static_cast<std::uint8_t>(255 * std::clamp(1.5 - std::abs(4 * t - 1), 0.0, 1.0)),
          static_cast<std::uint8_t>(255 * std::clamp(1.5 - std::abs(4 * t - 2), 0.0, 1.0)),
          static_cast<std::uint8_t>(255 * std::clamp(1.5 - std::abs(4 * t - 3), 0.0, 1.0))};
}

struct Sheet {
  Canvas canvas;
  int col = 0, row = 0, cols;
  Sheet(int columns, int rows)
      : canvas(columns * (kTileW + kGap) + kGap, rows * (kTileH + kGap + kLabel) + kGap + 30, {235, 235, 235}), cols(columns) {}
  // Top-left of the next tile, labelled.
  std::pair<int, int> next(const std::string& label) {
    const int x = kGap + col * (kTileW + kGap), y = 30 + kGap + row * (kTileH + kGap + kLabel);
    canvas.text(x, y, label, kInk);
    if (++col == cols) {
      col = 0;
      ++row;
    }
    return {x, y + kLabel};
  }
};

void draw_map(Canvas& c, int x0, int y0, const RobotSystem& sys) {
  const sim::WorldSpec& w = sys.config().world;
  double xmin = w.floor_min_m[0], xmax = w.floor_max_m[0], ymin = w.floor_min_m[1], ymax = w.floor_max_m[1];
  if (w.floor_texture.empty()) { xmin = -5; xmax = 5; ymin = -5; ymax = 5; }
  const double s = std::min((kTileW - 8) / (xmax - xmin), (kTileH - 8) / (ymax - ymin));
  auto px = [&](double x) { return x0 + 4 + (x - xmin) * s; };
  auto py = [&](double y) { return y0 + kTileH - 4 - (y - ymin) * s; };
  c.fill_rect(x0, y0, x0 + kTileW - 1, y0 + kTileH - 1, {250, 250, 250});
  for (const auto& wl : w.walls) c.line(px(wl.from_m[0]), py(wl.from_m[1]), px(wl.to_m[0]), py(wl.to_m[1]), {60, 60, 60}, 2);
  for (const auto& b : w.boxes) {
    const double cy = std::cos(b.yaw_rad), sy = std::sin(b.yaw_rad), hx = b.size_m[0] / 2, hy = b.size_m[1] / 2;
    double cx[4], cyy[4];
    const double sx[4] = {-hx, hx, hx, -hx}, syy[4] = {-hy, -hy, hy, hy};
    for (int k = 0; k < 4; ++k) {
      cx[k] = b.centre_m[0] + cy * sx[k] - sy * syy[k];
      cyy[k] = b.centre_m[1] + sy * sx[k] + cy * syy[k];
    }
    for (int k = 0; k < 4; ++k) c.line(px(cx[k]), py(cyy[k]), px(cx[(k + 1) % 4]), py(cyy[(k + 1) % 4]), {150, 90, 30}, 1);
  }
  for (const auto& p : w.posters) c.dot(px(p.centre_m[0]), py(p.centre_m[1]), 2, {30, 140, 30});
  const TrajectoryLog& log = sys.trajectory();
  for (std::size_t i = 1; i < log.size(); ++i)
    if (log.at(i).has_truth)
      c.line(px(log.at(i - 1).true_x_m), py(log.at(i - 1).true_y_m), px(log.at(i).true_x_m), py(log.at(i).true_y_m), {220, 50, 40}, 2);
  for (const auto& wp : sys.config().waypoints) c.ring(px(wp.x_m), py(wp.y_m), 3, {120, 120, 120});
  const double t = sys.sim_time_s();
  for (std::size_t i = 0; i < sys.sensors().actors().people(); ++i) {
    const sim::PersonState ps = sys.sensors().actors().person(i, t);
    c.dot(px(ps.x_m), py(ps.y_m), 4, {40, 80, 220});
  }
}
}  // namespace

std::string write_sim_preview(RobotSystem& sys, double seconds, const std::string& png_path) {
  SimSensorSuite& s = sys.sensors();
  constexpr int kShots = 3;
  int tiles = 1;  // map
  if (s.mono()) tiles += kShots;
  if (s.forward()) tiles += kShots;
  if (s.stereo()) tiles += kShots + 1;
  if (s.tof()) tiles += 2;
  const int cols = 4;
  Sheet sheet(cols, (tiles + cols - 1) / cols);
  char label[128];
  std::snprintf(label, sizeof label, "robot sim %s  (seed %llu, %.1f s)", sys.config().scenario.c_str(),
                static_cast<unsigned long long>(sys.config().sim.seed), seconds);
  sheet.canvas.text(kGap, 8, label, kInk, 2);

  // Frames are taken at the end of each third of the run.
  struct Shot {
    double t;
    std::vector<std::uint8_t> mono, forward, left, right;
  };
  std::vector<Shot> shots;
  std::vector<float> tof_depth;
  std::vector<std::uint16_t> tof_amp;
  std::atomic<bool> stop{false};
  auto latest_image = [](auto* dev, std::vector<std::uint8_t>& out) {
    hal::ImagePool::Lease lease, newest;
    while (dev->read(lease) == hal::Status::Ok) newest = std::move(lease);
    if (!newest.valid()) return;
    const hal::ImageView& v = newest.meta().image;
    out.assign(v.data, v.data + static_cast<std::ptrdiff_t>(v.stride_bytes) * v.height);
  };
  for (int k = 0; k < kShots; ++k) {
    sys.advance_lockstep(seconds / kShots, stop);
    Shot shot;
    shot.t = sys.sim_time_s();
    if (s.mono()) latest_image(s.mono(), shot.mono);
    if (s.forward()) latest_image(s.forward(), shot.forward);
    if (s.stereo()) {
      hal::StereoPool::Lease lease, newest;
      while (s.stereo()->read(lease) == hal::Status::Ok) newest = std::move(lease);
      if (newest.valid()) {
        const auto& f = newest.meta();
        shot.left.assign(f.left.data, f.left.data + static_cast<std::ptrdiff_t>(f.left.stride_bytes) * f.left.height);
        shot.right.assign(f.right.data, f.right.data + static_cast<std::ptrdiff_t>(f.right.stride_bytes) * f.right.height);
      }
    }
    if (s.tof() && k == kShots - 1) {
      hal::TofPool::Lease lease, newest;
      while (s.tof()->read(lease) == hal::Status::Ok) newest = std::move(lease);
      if (newest.valid()) {
        const auto& f = newest.meta();
        const auto n = static_cast<std::size_t>(f.depth_m.width * f.depth_m.height);
        const auto* d = reinterpret_cast<const float*>(f.depth_m.data);
        const auto* a = reinterpret_cast<const std::uint16_t*>(f.amplitude.data);
        tof_depth.assign(d, d + n);
        tof_amp.assign(a, a + n);
      }
    }
    shots.push_back(std::move(shot));
  }

  for (const Shot& sh : shots)
    if (s.mono() && !sh.mono.empty()) {
      std::snprintf(label, sizeof label, "mono camera  t=%.1fs", sh.t);
      auto [x, y] = sheet.next(label);
      blit_grey(sheet.canvas, x, y, sh.mono.data(), s.mono()->spec().width, s.mono()->spec().height, s.mono()->spec().width);
    }
  for (const Shot& sh : shots)
    if (s.forward() && !sh.forward.empty()) {
      std::snprintf(label, sizeof label, "forward camera  t=%.1fs", sh.t);
      auto [x, y] = sheet.next(label);
      blit_grey(sheet.canvas, x, y, sh.forward.data(), s.forward()->spec().width, s.forward()->spec().height, s.forward()->spec().width);
    }
  if (s.stereo()) {
    const auto& sp = s.stereo()->spec();
    for (const Shot& sh : shots)
      if (!sh.left.empty()) {
        std::snprintf(label, sizeof label, "stereo left  t=%.1fs", sh.t);
        auto [x, y] = sheet.next(label);
        blit_grey(sheet.canvas, x, y, sh.left.data(), sp.width, sp.height, sp.width);
      }
    if (!shots.back().right.empty()) {
      std::snprintf(label, sizeof label, "stereo right  t=%.1fs", shots.back().t);
      auto [x, y] = sheet.next(label);
      blit_grey(sheet.canvas, x, y, shots.back().right.data(), sp.width, sp.height, sp.width);
    }
  }
  if (s.tof() && !tof_depth.empty()) {
    const int w = s.tof()->spec().width, h = s.tof()->spec().height;
    auto [x, y] = sheet.next("ToF depth (near warm, far cool, black invalid)");
    const double sc = std::min(static_cast<double>(kTileW) / w, static_cast<double>(kTileH) / h);
    for (int yy = 0; yy < static_cast<int>(h * sc); ++yy)
      for (int xx = 0; xx < static_cast<int>(w * sc); ++xx)
        sheet.canvas.set(x + xx, y + yy, depth_colour(tof_depth[static_cast<std::size_t>(static_cast<int>(yy / sc) * w + static_cast<int>(xx / sc))], 6.0F));
    auto [ax, ay] = sheet.next("ToF amplitude (log)");
    std::vector<std::uint8_t> g(tof_amp.size());
    for (std::size_t i = 0; i < g.size(); ++i)
      g[i] = static_cast<std::uint8_t>(std::clamp(std::log1p(static_cast<double>(tof_amp[i])) / std::log(65536.0) * 255.0 * 1.3 - 40, 0.0, 255.0));
    blit_grey(sheet.canvas, ax, ay, g.data(), w, h, w);
  }
  auto [mx, my] = sheet.next("top-down map: walls, boxes, path (red), people (blue)");
  draw_map(sheet.canvas, mx, my, sys);
  std::string err;
  if (!write_png(png_path, sheet.canvas, &err)) return err;
  return {};
}

}  // namespace robot::app
