#pragma once
// Everything one robot's YAML file says, checked and with units in every name.
#include <cstdint>
#include <string>
#include <vector>

#include "app/config/driver_config.hpp"
#include "app/config/network_config.hpp"
#include "control/safety_supervisor.hpp"
#include "control/unicycle_controller.hpp"
#include "control/waypoint_mission.hpp"
#include "control/wheel_odometry.hpp"
#include "hal_sim/sim_base_device.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/sim_world.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::app {

struct LoopSettings {
  double rate_hz = 100;
  int priority = 0;
  int cpu = -1;
};

// Where a group of threads runs that has no rate of its own (the estimator pipelines are driven by
// their sensors): SCHED_FIFO priority (0: the normal scheduler) and CPU (-1: any).
struct ThreadPlacement {
  int priority = 0;
  int cpu = -1;
};

// The IMU loop is device I/O: it runs just under base I/O, on base I/O's CPU.
inline int imu_loop_priority(const LoopSettings& base_io) { return base_io.priority > 4 ? base_io.priority - 4 : (base_io.priority > 0 ? 1 : 0); }

struct BaseSettings {
  std::string driver = "sim";
  double wheel_radius_m = 0.1;
  double wheel_separation_m = 0.45;
  double max_wheel_rate_radps = 12.0;
  double footprint_radius_m = 0.3;  // the disc about base_link the robot fills (collisions, obstacle stop)
};

struct SimSettings {
  std::uint64_t seed = 1;
  double physics_rate_hz = 1000;
  double time_limit_s = 600;  // sim.time_limit_s: a lockstep run without --duration stops here at the latest
  sim::SimBaseParams base;  // model and drive behaviour; geometry copied from BaseSettings
  std::vector<sim::EStopEvent> estop_events;
  std::vector<sim::ResetEvent> reset_events;  // the operator's reset button
};

// mission.driven_on: what the waypoint mission steers on. Odometry is the robot's own estimate (the
// autonomous case); ground_truth, in simulation only, is the simulator's true pose, for a scenario
// whose drive stands for an operator's (a recorded dataset; app/robotd/truth_driver.hpp).
enum class MissionDrive { Odometry, GroundTruth };

struct RobotConfig {
  std::string source_file;
  std::string robot_name = "robot";
  std::string scenario = "square";
  BaseSettings base;
  control::UnicycleGains gains;
  control::UnicycleLimits limits;
  control::SafetyLimits safety;
  bool obstacle_stop = true;  // obstacle_stop.enabled: the safety supervisor stops for what a pipeline sees ahead
  double steering_timeout_s = 0.5;  // steering.timeout_s: a pipeline's command older than this stops the robot
  NetworkConfig network;            // network: the live Foxglove view and the ROS 2 link (both off by default)
  control::MissionParams mission;
  MissionDrive mission_driven_on = MissionDrive::Odometry;
  std::string mission_driven_on_file;  // the file that set mission.driven_on (its errors name it)
  std::vector<control::Waypoint> waypoints;
  control::WheelOdometryParams odometry;
  LoopSettings control_loop{100, 80, -1};
  LoopSettings base_io_loop{100, 82, -1};
  LoopSettings housekeeping_loop{10, 0, -1};
  // loops.pipelines: every estimator pipeline (ToF odometry and fusion today). Normal scheduling by
  // default: a pipeline that overruns then shares the CPU with housekeeping (the watchdog path)
  // instead of starving it, and never delays control, base I/O or the IMU.
  ThreadPlacement pipelines;
  double watchdog_check_s = 0.5;
  SimSettings sim;
  DriverSettings drivers;    // real drivers (base.driver cia402, imu, safety_io) and HIL
  bool tof_odometry = true;  // estimators.tof_odometry: runs when the robot has a ToF camera and an IMU
  bool scene_reconstruction = false;  // estimators.scene_reconstruction: runs when the robot has a mono camera
  bool person_following = false;  // estimators.person_following: runs on the stereo camera and steers the robot
  bool arm_tracking = false;  // estimators.arm_tracking: model-based arm tracking on the mono camera
  int arm_tracking_arm = 0;   // estimators.arm_tracking_arm: which scenario arm (simulation, no model file)
  std::string arm_tracking_model;  // estimators.arm_tracking_model: an arm model file (robot track-arm's format)
  // Visual teach and repeat (robotd --teach DIR / --repeat DIR, not a robot-file key): the map
  // directory to record while the mission drives, or to follow with the forward camera.
  std::string teach_map_dir, repeat_map_dir;
  sim::SensorSpecs sensors;  // simulated sensors (robot file, overridden by the scenario)
  sim::WorldSpec world;      // from the scenario
};

// Loads and validates a robot file. Throws ConfigError naming file, line and key. A file with
// real drives (base.driver cia402) must also name a real driver for every device it uses (the
// safety lines among them) and may not enable a simulated sensor unless it is a HIL file.
RobotConfig load_robot_config(const std::string& file);

// A robot file for the real robot: real drives, not a HIL run. Nothing simulated runs then.
inline bool runs_on_hardware(const RobotConfig& cfg) { return cfg.base.driver != "sim" && !cfg.drivers.hil; }

// Applies a scenario file (mission and sim sections) over a loaded config.
void apply_scenario(RobotConfig& cfg, const std::string& scenario_file);

}  // namespace robot::app
