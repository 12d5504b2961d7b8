#include "app/robotd/sim_config.hpp"

#include "app/config/config_error.hpp"
#include "app/robotd/data_paths.hpp"

namespace robot::app {

namespace {
void apply_named_scenario(RobotConfig& cfg, const std::string& name) {
  const std::string scenario_file = resolve_scenario(name);
  if (scenario_file.empty())
    throw ConfigError(name, 0, 0, "", "unknown scenario '" + name + "' (no such file in hal_sim/scenarios/)");
  apply_scenario(cfg, scenario_file);
}
}  // namespace

RobotConfig load_sim_config(const std::string& scenario) {
  const std::string file = find_data_file("config", "sim.yaml");
  if (file.empty()) throw ConfigError("sim.yaml", 0, 0, "", "cannot find the simulated robot's file (set ROBOTD_DATA_DIR)");
  RobotConfig cfg = load_robot_config(file);
  apply_named_scenario(cfg, scenario.empty() ? cfg.scenario : scenario);
  return cfg;
}

RobotConfig load_robot_file(const std::string& file) {
  RobotConfig cfg = load_robot_config(file);
  // In a hardware-in-the-loop run the twins live in a simulated world: the robot's scenario
  // gives it (and the mission). On the robot itself the mission comes from the file.
  if (cfg.drivers.hil) apply_named_scenario(cfg, cfg.scenario);
  return cfg;
}

}  // namespace robot::app
