#include "estimation/scene_reconstruction/obstacle_grid.hpp"

#include <algorithm>
#include <cmath>

namespace robot::scene {

void ObstacleGrid::configure(const ObstacleGridParams& p) {
  p_ = p;
  cells_.assign(static_cast<std::size_t>(p.cols) * static_cast<std::size_t>(p.rows), GridCell{});
}

void ObstacleGrid::reset() { std::fill(cells_.begin(), cells_.end(), GridCell{}); }

bool ObstacleGrid::cell_of(double x, double y, int& col, int& row) const {
  col = static_cast<int>(std::floor((x - p_.min_x_m) / p_.resolution_m));
  row = static_cast<int>(std::floor((y - p_.min_y_m) / p_.resolution_m));
  return col >= 0 && row >= 0 && col < p_.cols && row < p_.rows;
}

GridContribution ObstacleGrid::contribution_of(const Eigen::Vector3d& p) const {
  int c = 0, r = 0;
  if (!cell_of(p.x(), p.y(), c, r) || p.z() > p_.max_height_m) return {};
  return {r * p_.cols + c, p.z() > p_.obstacle_height_m};
}

GridContribution ObstacleGrid::add_point(const Eigen::Vector3d& p) {
  const GridContribution k = contribution_of(p);
  if (k.cell < 0) return k;
  GridCell& g = cells_[static_cast<std::size_t>(k.cell)];
  std::uint16_t& n = k.obstacle ? g.obstacle_points : g.floor_points;
  if (n < 65535) ++n;
  g.max_height_m = std::max(g.max_height_m, static_cast<float>(p.z()));
  return k;
}

void ObstacleGrid::remove(const GridContribution& k) {
  if (k.cell < 0 || static_cast<std::size_t>(k.cell) >= cells_.size()) return;
  GridCell& g = cells_[static_cast<std::size_t>(k.cell)];
  std::uint16_t& n = k.obstacle ? g.obstacle_points : g.floor_points;
  if (n > 0 && n < 65535) --n;  // a saturated count stays saturated
}

// A cell whose floor was seen more often than anything above it is floor with a stray point in it
// (a feature mapped from a short baseline): an obstacle stands on the floor and hides it.
bool ObstacleGrid::is_obstacle(int c, int r) const {
  const GridCell& g = cell(c, r);
  return g.obstacle_points >= p_.min_obstacle_points && g.obstacle_points * p_.floor_majority >= g.floor_points;
}
bool ObstacleGrid::is_seen(int c, int r) const { return cell(c, r).obstacle_points + cell(c, r).floor_points > 0; }

NearestObstacle ObstacleGrid::nearest_in_corridor(const Eigen::Isometry3d& T_ob, double half_width, double look_ahead) const {
  NearestObstacle best;
  const Eigen::Isometry3d T_bo = T_ob.inverse();
  // Only the cells of the rectangle's bounding box are visited.
  const Eigen::Vector3d corners[4] = {T_ob * Eigen::Vector3d(0, -half_width, 0), T_ob * Eigen::Vector3d(0, half_width, 0),
                                      T_ob * Eigen::Vector3d(look_ahead, -half_width, 0), T_ob * Eigen::Vector3d(look_ahead, half_width, 0)};
  double x0 = corners[0].x(), x1 = x0, y0 = corners[0].y(), y1 = y0;
  for (const Eigen::Vector3d& c : corners) {
    x0 = std::min(x0, c.x()); x1 = std::max(x1, c.x());
    y0 = std::min(y0, c.y()); y1 = std::max(y1, c.y());
  }
  int c0 = 0, r0 = 0, c1 = 0, r1 = 0;
  cell_of(x0, y0, c0, r0);
  cell_of(x1, y1, c1, r1);
  for (int r = std::max(0, r0); r <= std::min(p_.rows - 1, r1); ++r)
    for (int c = std::max(0, c0); c <= std::min(p_.cols - 1, c1); ++c) {
      if (!is_obstacle(c, r)) continue;
      const Eigen::Vector2d m = centre(c, r);
      const Eigen::Vector3d b = T_bo * Eigen::Vector3d(m.x(), m.y(), 0);
      if (b.x() < 0 || b.x() > look_ahead || std::abs(b.y()) > half_width) continue;
      if (!best.found || b.x() < best.distance_m) best = {true, b.x(), m.x(), m.y(), cell(c, r).max_height_m};
    }
  return best;
}

}  // namespace robot::scene
