#pragma once
#include <string>

#include "app/config/robot_config.hpp"

namespace robot::app {

// The simulated robot (the shipped sim.yaml) in a scenario (a name among the shipped scenarios or a
// path; empty = the robot's default). Throws ConfigError naming the file and what is wrong.
RobotConfig load_sim_config(const std::string& scenario);

// A robot file given with --config; with hil.enabled its scenario (robot.scenario) is applied.
RobotConfig load_robot_file(const std::string& file);

}  // namespace robot::app
