#include "app/config/robot_config.hpp"

#include <algorithm>
#include <limits>

#include "app/config/config_map.hpp"
#include "app/config/world_config.hpp"

namespace robot::app {

namespace {
constexpr double kBig = 1e6;

LoopSettings read_loop(ConfigMap& parent, const std::string& key, const LoopSettings& def, double max_rate_hz) {
  ConfigMap m = parent.map(key);
  LoopSettings s;
  s.rate_hz = m.number("rate_hz", def.rate_hz, 0.1, max_rate_hz);
  s.priority = static_cast<int>(m.integer("priority", def.priority, 0, 99));
  s.cpu = static_cast<int>(m.integer("cpu", def.cpu, -1, 1023));
  m.finish();
  return s;
}

void read_mission(ConfigMap m, RobotConfig& cfg, bool required) {
  cfg.mission.pass_tolerance_m = m.number("pass_tolerance_m", cfg.mission.pass_tolerance_m, 0.01, 10);
  cfg.mission.goal_tolerance_m = m.number("goal_tolerance_m", cfg.mission.goal_tolerance_m, 0.005, 5);
  const auto pts = m.points("waypoints_m", required, -kBig, kBig, 1000);
  if (!pts.empty()) {
    cfg.waypoints.clear();
    for (const auto& p : pts) cfg.waypoints.push_back({p[0], p[1]});
  }
  m.finish();
}

void read_sim(ConfigMap m, RobotConfig& cfg) {
  SimSettings& s = cfg.sim;
  s.seed = static_cast<std::uint64_t>(m.integer("seed", static_cast<std::int64_t>(s.seed), 0,
                                                std::numeric_limits<std::int64_t>::max()));
  s.physics_rate_hz = m.number("physics_rate_hz", s.physics_rate_hz, 10, 20000);
  auto& mp = s.base.model;
  mp.motor_time_constant_s = m.number("motor_time_constant_s", mp.motor_time_constant_s, 0, 2);
  mp.max_wheel_accel_radps2 = m.number("max_wheel_accel_radps2", mp.max_wheel_accel_radps2, 0.1, 1e4);
  mp.wheel_slip_std = m.number("wheel_slip_std", mp.wheel_slip_std, 0, 0.5);
  mp.encoder_counts_per_rev = m.number("encoder_counts_per_rev", mp.encoder_counts_per_rev, 16, 1e9);
  s.base.drive_timeout_s = m.number("drive_timeout_s", s.base.drive_timeout_s, 0.01, 10);
  s.base.velocity_noise_radps = m.number("velocity_noise_radps", s.base.velocity_noise_radps, 0, 10);
  const auto start = m.numbers("start_pose", 3, {s.base.start.x_m, s.base.start.y_m, s.base.start.yaw_rad}, -kBig, kBig);
  s.base.start = {start[0], start[1], start[2]};
  std::vector<ConfigMap> events = m.maps("estop_events", 100);
  if (!events.empty()) s.estop_events.clear();
  for (ConfigMap& e : events) {
    sim::EStopEvent ev;
    ev.at_s = e.required_number("at_s", 0, kBig);
    ev.duration_s = e.required_number("duration_s", 0, kBig);
    e.finish();
    s.estop_events.push_back(ev);
  }
  m.finish();
}
}  // namespace

RobotConfig load_robot_config(const std::string& file) {
  ConfigMap root(load_yaml_file(file), file, "");
  RobotConfig cfg;
  cfg.source_file = file;

  {
    ConfigMap m = root.map("robot", true);
    cfg.robot_name = m.required_string("name");
    cfg.scenario = m.string("scenario", cfg.scenario);
    m.finish();
  }
  {
    ConfigMap m = root.map("base", true);
    cfg.base.driver = m.required_string("driver", {"sim", "cia402"});
    cfg.base.wheel_radius_m = m.required_number("wheel_radius_m", 0.01, 2);
    cfg.base.wheel_separation_m = m.required_number("wheel_separation_m", 0.05, 5);
    cfg.base.max_wheel_rate_radps = m.number("max_wheel_rate_radps", cfg.base.max_wheel_rate_radps, 0.1, 1000);
    m.finish();
  }
  {
    ConfigMap m = root.map("limits", true);
    auto& L = cfg.limits;
    L.max_speed_mps = m.required_number("max_speed_mps", 0.01, 10);
    L.max_reverse_speed_mps = m.number("max_reverse_speed_mps", L.max_reverse_speed_mps, 0, 10);
    L.max_accel_mps2 = m.number("max_accel_mps2", L.max_accel_mps2, 0.01, 20);
    L.max_decel_mps2 = m.number("max_decel_mps2", L.max_decel_mps2, 0.01, 20);
    L.max_yaw_rate_radps = m.required_number("max_yaw_rate_radps", 0.01, 20);
    L.max_yaw_accel_radps2 = m.number("max_yaw_accel_radps2", L.max_yaw_accel_radps2, 0.01, 100);
    cfg.safety.command_timeout_s = m.number("command_timeout_s", cfg.safety.command_timeout_s, 0.005, 10);
    // The supervisor's clamp sits a little above the controller's own limits: it catches faults,
    // it does not shape normal motion.
    cfg.safety.max_speed_mps = m.number("safety_max_speed_mps", L.max_speed_mps * 1.1, 0.01, 10);
    cfg.safety.max_yaw_rate_radps = m.number("safety_max_yaw_rate_radps", L.max_yaw_rate_radps * 1.1, 0.01, 20);
    m.finish();
  }
  {
    ConfigMap m = root.map("controller");
    cfg.gains.k_distance_per_s = m.number("k_distance_per_s", cfg.gains.k_distance_per_s, 0.01, 100);
    cfg.gains.k_heading_per_s = m.number("k_heading_per_s", cfg.gains.k_heading_per_s, 0.01, 100);
    cfg.gains.slow_down_off_heading = m.boolean("slow_down_off_heading", cfg.gains.slow_down_off_heading);
    m.finish();
  }
  {
    ConfigMap m = root.map("odometry");
    cfg.odometry.slip_variance_per_m = m.number("slip_variance_per_m", cfg.odometry.slip_variance_per_m, 0, 1);
    m.finish();
  }
  read_mission(root.map("mission"), cfg, /*required=*/false);
  {
    ConfigMap m = root.map("loops");
    cfg.control_loop = read_loop(m, "control", cfg.control_loop, 1000);
    cfg.base_io_loop = read_loop(m, "base_io", cfg.base_io_loop, 1000);
    cfg.housekeeping_loop = read_loop(m, "housekeeping", cfg.housekeeping_loop, 100);
    m.finish();
  }
  {
    ConfigMap m = root.map("supervisor");
    cfg.watchdog_check_s = m.number("watchdog_check_s", cfg.watchdog_check_s, 0.05, 60);
    m.finish();
  }
  read_sim(root.map("sim"), cfg);
  read_sensors(root.map("sensors"), cfg.sensors);
  read_driver_sections(root, cfg.base.driver, cfg.drivers);
  {
    ConfigMap m = root.map("estimators");
    cfg.tof_odometry = m.boolean("tof_odometry", cfg.tof_odometry);
    m.finish();
  }
  root.finish();

  auto& mp = cfg.sim.base.model;
  mp.wheel_radius_m = cfg.base.wheel_radius_m;
  mp.wheel_separation_m = cfg.base.wheel_separation_m;
  mp.max_wheel_rate_radps = cfg.base.max_wheel_rate_radps * 1.25;
  cfg.sim.base.seed = cfg.sim.seed;
  cfg.odometry.wheel_radius_m = cfg.base.wheel_radius_m;
  cfg.odometry.wheel_separation_m = cfg.base.wheel_separation_m;
  cfg.odometry.max_wheel_step_rad = cfg.base.max_wheel_rate_radps * 2.0;  // 2 s of full speed in one step
  return cfg;
}

namespace {
void apply_scenario_file(RobotConfig& cfg, const std::string& scenario_file, int depth) {
  ConfigMap root(load_yaml_file(scenario_file), scenario_file, "");
  // `extends: NAME` starts from the scenario NAME.yaml beside this one, then applies this file
  // over it (a repeat run of a taught route, say, with another start pose and lighting).
  const std::string base = root.string("extends", "");
  if (!base.empty()) {
    if (depth >= 4) root.fail("extends", "scenarios extend each other too deeply (a cycle?)");
    const std::string dir = scenario_file.substr(0, scenario_file.find_last_of('/') + 1);
    apply_scenario_file(cfg, dir + base + ".yaml", depth + 1);
  }
  cfg.scenario = root.required_string("name");
  root.string("description", "");
  read_mission(root.map("mission", base.empty()), cfg, /*required=*/base.empty());
  read_sim(root.map("sim"), cfg);
  read_sensors(root.map("sensors"), cfg.sensors);
  if (base.empty() || root.has("world")) {
    cfg.world = sim::WorldSpec{};
    read_world(root.map("world"), cfg.world);
  } else {
    root.map("world").finish();
  }
  {
    // A scenario may set the robot's speed limit (e.g. the corridor run at 0.6 m/s).
    ConfigMap m = root.map("limits");
    cfg.limits.max_speed_mps = m.number("max_speed_mps", cfg.limits.max_speed_mps, 0.01, 10);
    cfg.safety.max_speed_mps = std::max(cfg.safety.max_speed_mps, cfg.limits.max_speed_mps * 1.1);
    m.finish();
  }
  if (root.has("lighting")) read_lighting(root, cfg.world.lighting);  // replaces the base world's lighting
  root.finish();
  cfg.sim.base.seed = cfg.sim.seed;
}
}  // namespace

void apply_scenario(RobotConfig& cfg, const std::string& scenario_file) { apply_scenario_file(cfg, scenario_file, 0); }

}  // namespace robot::app
