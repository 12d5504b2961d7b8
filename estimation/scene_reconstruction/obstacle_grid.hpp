#pragma once
// The obstacle map: a 2D grid in the odom frame filled with the reconstructed points. A cell is an
// obstacle when enough points above the floor threshold (0.2 m by default) fell into it; points
// below count as floor, so the map also says what was seen free. The nearest obstacle inside the
// driving corridor ahead of the robot is what the safety supervisor needs. A point's contribution
// can be taken back (remove), so that a point whose estimate is refined moves with it
// (FeatureMapLink). Allocation-free after configure().
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace robot::scene {

struct ObstacleGridParams {
  double resolution_m = 0.1;
  double min_x_m = -5, min_y_m = -5;
  int cols = 500, rows = 100;
  double obstacle_height_m = 0.2;   // points above this are obstacles
  double max_height_m = 2.2;        // above this: the ceiling or a wall's top, not in the way
  int min_obstacle_points = 2;      // points a cell needs before it is an obstacle
  int floor_majority = 1;           // not an obstacle if floor points outnumber obstacle points this many times
};

struct GridCell {
  std::uint16_t floor_points = 0, obstacle_points = 0;
  float max_height_m = 0;
};

// What one point added to the grid: its cell (row * cols + col; -1: nothing, the point fell off the
// grid or above max_height_m) and whether it counted there as obstacle or floor.
struct GridContribution {
  std::int32_t cell = -1;
  bool obstacle = false;
  bool operator==(const GridContribution&) const = default;
};

struct NearestObstacle {
  bool found = false;
  double distance_m = 0;  // along the robot's x axis, from base_link
  double x_m = 0, y_m = 0, height_m = 0;
};

class ObstacleGrid {
 public:
  void configure(const ObstacleGridParams& p);
  void reset();
  GridContribution add_point(const Eigen::Vector3d& p_odom);
  // Where add_point would put the point, without adding it.
  GridContribution contribution_of(const Eigen::Vector3d& p_odom) const;
  // Takes back what an add_point returned (a cell's max_height_m stays: it is the highest ever seen).
  void remove(const GridContribution& c);
  bool is_obstacle(int col, int row) const;
  bool is_seen(int col, int row) const;
  // The nearest obstacle cell whose centre lies ahead of base_link within the corridor's half width
  // and the look-ahead.
  NearestObstacle nearest_in_corridor(const Eigen::Isometry3d& T_odom_base, double half_width_m, double look_ahead_m) const;

  const ObstacleGridParams& params() const { return p_; }
  const GridCell& cell(int col, int row) const { return cells_[static_cast<std::size_t>(row * p_.cols + col)]; }
  bool cell_of(double x, double y, int& col, int& row) const;
  Eigen::Vector2d centre(int col, int row) const {
    return {p_.min_x_m + (col + 0.5) * p_.resolution_m, p_.min_y_m + (row + 0.5) * p_.resolution_m};
  }

 private:
  ObstacleGridParams p_;
  std::vector<GridCell> cells_;
};

}  // namespace robot::scene
