#pragma once
// What `robot reconstruct` writes besides its JSON: the obstacle map as a PNG (green floor, yellow
// above the obstacle height, red above 0.5 m) and the points as an ASCII PLY.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/scene_reconstruction/obstacle_grid.hpp"

namespace robot::app {
bool write_obstacle_map_png(const std::string& path, const scene::ObstacleGrid& g, std::string* error);
bool write_cloud_ply(const std::string& path, const std::vector<Eigen::Vector3d>& pts, std::string* error);
}  // namespace robot::app
