#pragma once
// The `world:` and `sensors:` sections of robot and scenario files.
#include "app/config/config_map.hpp"
#include "app/config/sensor_driver_config.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::app {

void read_world(ConfigMap m, sim::WorldSpec& world);
// `world_additions:` of a scenario that extends another: boxes added to the inherited world (an
// obstacle on a taught route), with its textures.
void read_world_additions(ConfigMap m, sim::WorldSpec& world);
// The `lighting:` list of `parent` (keys in time order), replacing `keys`.
void read_lighting(ConfigMap& parent, std::vector<sim::LightKey>& keys);
// Reads over `sensors` (values already there are the defaults), so a scenario can override the robot.
// With `drivers` (a robot file), each camera role may also name the driver that feeds it; a
// scenario (no `drivers`) describes the simulated world only, and a `driver` key there is unknown.
void read_sensors(ConfigMap m, sim::SensorSpecs& sensors, SensorDrivers* drivers = nullptr);

}  // namespace robot::app
