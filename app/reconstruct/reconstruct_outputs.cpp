#include "app/reconstruct/reconstruct_outputs.hpp"

#include <cstdio>

#include "app/report/canvas.hpp"

namespace robot::app {

bool write_obstacle_map_png(const std::string& path, const scene::ObstacleGrid& g, std::string* error) {
  const scene::ObstacleGridParams& p = g.params();
  // Only the part of the grid that saw anything, 4 px per cell, x to the right, y up.
  int c0 = p.cols, c1 = -1, r0 = p.rows, r1 = -1;
  for (int r = 0; r < p.rows; ++r)
    for (int c = 0; c < p.cols; ++c)
      if (g.is_seen(c, r)) {
        c0 = std::min(c0, c); c1 = std::max(c1, c);
        r0 = std::min(r0, r); r1 = std::max(r1, r);
      }
  if (c1 < 0) { c0 = r0 = 0; c1 = r1 = 0; }
  constexpr int kPx = 4;
  Canvas canvas((c1 - c0 + 1) * kPx, (r1 - r0 + 1) * kPx, {40, 40, 40});
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      if (!g.is_seen(c, r)) continue;
      Rgb col{60, 170, 60};  // floor
      if (g.is_obstacle(c, r)) col = g.cell(c, r).max_height_m > 0.5F ? Rgb{220, 40, 30} : Rgb{235, 210, 40};
      const int x = (c - c0) * kPx, y = (r1 - r) * kPx;
      canvas.fill_rect(x, y, x + kPx - 1, y + kPx - 1, col);
    }
  return write_png(path, canvas, error);
}

bool write_cloud_ply(const std::string& path, const std::vector<Eigen::Vector3d>& pts, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = path + ": cannot open for writing";
    return false;
  }
  std::fprintf(f, "ply\nformat ascii 1.0\nelement vertex %zu\nproperty float x\nproperty float y\nproperty float z\nend_header\n", pts.size());
  for (const Eigen::Vector3d& p : pts) std::fprintf(f, "%.4f %.4f %.4f\n", p.x(), p.y(), p.z());
  const bool ok = std::fclose(f) == 0;
  if (!ok && error) *error = path + ": write failed";
  return ok;
}

}  // namespace robot::app
