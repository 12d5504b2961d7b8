#pragma once
#include <string>

#include "app/config/robot_config.hpp"
#include "app/robotd/trajectory_log.hpp"

namespace robot::app {

// Top-down plot: planned waypoint path, wheel-odometry estimate and true path, 1 m grid.
bool write_trajectory_plot(const std::string& path, const RobotConfig& cfg, const TrajectoryLog& log, std::string* error);

}  // namespace robot::app
