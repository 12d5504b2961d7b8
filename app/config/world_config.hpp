#pragma once
// The `world:` and `sensors:` sections of robot and scenario files.
#include "app/config/config_map.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::app {

void read_world(ConfigMap m, sim::WorldSpec& world);
// The `lighting:` list of `parent` (keys in time order), replacing `keys`.
void read_lighting(ConfigMap& parent, std::vector<sim::LightKey>& keys);
// Reads over `sensors` (values already there are the defaults), so a scenario can override the robot.
void read_sensors(ConfigMap m, sim::SensorSpecs& sensors);

}  // namespace robot::app
