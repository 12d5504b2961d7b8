#include "app/robotd/sim_config.hpp"

#include "app/config/config_error.hpp"
#include "app/robotd/data_paths.hpp"

namespace robot::app {

RobotConfig load_sim_config(const std::string& scenario) {
  const std::string file = find_data_file("config", "sim.yaml");
  if (file.empty()) throw ConfigError("sim.yaml", 0, 0, "", "cannot find the simulated robot's file (set ROBOTD_DATA_DIR)");
  RobotConfig cfg = load_robot_config(file);
  const std::string name = scenario.empty() ? cfg.scenario : scenario;
  const std::string scenario_file = resolve_scenario(name);
  if (scenario_file.empty())
    throw ConfigError(name, 0, 0, "", "unknown scenario '" + name + "' (no such file in hal_sim/scenarios/)");
  apply_scenario(cfg, scenario_file);
  return cfg;
}

}  // namespace robot::app
