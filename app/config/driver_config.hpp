#pragma once
// Which real drivers a robot file asks for, with their parameters, and whether they talk to real
// devices or, in a hardware-in-the-loop run, to hal_sim's byte-level twins.
#include <string>

#include "app/config/sensor_driver_config.hpp"
#include "drivers/canopen/wheel_drives.hpp"
#include "drivers/gpio/safety_io.hpp"
#include "drivers/xsens/xsens_mti.hpp"

namespace robot::app {

class ConfigMap;

struct DriverSettings {
  bool hil = false;                 // hil.enabled: every real driver runs against its twin
  std::string can_interface = "can0";
  drivers::canopen::WheelDriveParams wheels;
  std::string imu_driver = "none";  // none | xsens
  drivers::xsens::MtiParams mti;
  std::string safety_driver = "sim";  // sim (the simulator's inputs) | gpio
  std::string gpio_chip = "gpiochip0";
  drivers::gpio::SafetyIoParams safety_io;
  SensorDrivers sensors;  // sensors.<role>.driver: what feeds each camera role (sim: the simulated twin)
};

// `unix:PATH`: the CAN bus of drives in another process (`robot hil-twins`), over a UNIX socket.
inline bool bus_is_unix_socket(const std::string& interface) { return interface.rfind("unix:", 0) == 0; }

// Reads the `canopen`, `imu`, `safety_io` and `hil` sections (each optional).
void read_driver_sections(ConfigMap& root, const std::string& base_driver, DriverSettings& out);

}  // namespace robot::app
