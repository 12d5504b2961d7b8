#include "app/config/robot_config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>

#include "app/config/config_map.hpp"
#include "app/config/sim_error_config.hpp"
#include "app/config/world_config.hpp"

namespace robot::app {

namespace {
constexpr double kBig = 1e6;

// estimators.arm_tracking, _arm and _model (robot file or scenario).
void read_arm_tracking(ConfigMap& m, RobotConfig& cfg) {
  cfg.arm_tracking = m.boolean("arm_tracking", cfg.arm_tracking);
  cfg.arm_tracking_arm = static_cast<int>(m.integer("arm_tracking_arm", cfg.arm_tracking_arm, 0, 19));
  cfg.arm_tracking_model = m.string("arm_tracking_model", cfg.arm_tracking_model);
}

ThreadPlacement read_placement(ConfigMap& m, const ThreadPlacement& def) {
  ThreadPlacement s;
  s.priority = static_cast<int>(m.integer("priority", def.priority, 0, 99));
  // SCHED_FIFO 99 belongs to the kernel's own per-CPU threads (migration, watchdog): a loop there
  // can starve them, and nothing of ours can preempt it.
  if (s.priority == 99) m.fail("priority", "99 is the kernel's own real-time priority (migration and watchdog threads): use at most 98");
  s.cpu = static_cast<int>(m.integer("cpu", def.cpu, -1, 1023));
  const long cpus = ::sysconf(_SC_NPROCESSORS_CONF);
  if (s.cpu >= 0 && cpus > 0 && s.cpu >= cpus)
    m.fail("cpu", "CPU " + std::to_string(s.cpu) + " does not exist on this machine (it has " + std::to_string(cpus) +
                      ": 0 to " + std::to_string(cpus - 1) + "; -1 lets the kernel choose)");
  return s;
}

LoopSettings read_loop(ConfigMap& parent, const std::string& key, const LoopSettings& def, double max_rate_hz) {
  ConfigMap m = parent.map(key);
  LoopSettings s;
  s.rate_hz = m.number("rate_hz", def.rate_hz, 0.1, max_rate_hz);
  const ThreadPlacement p = read_placement(m, {def.priority, def.cpu});
  s.priority = p.priority;
  s.cpu = p.cpu;
  m.finish();
  return s;
}

// The robot's name goes into logs, the status line and report.json: printable, one line.
void check_robot_name(ConfigMap& m, const std::string& name) {
  if (name.empty()) m.fail("name", "must not be empty");
  if (name.size() > 64) m.fail("name", "is " + std::to_string(name.size()) + " characters, at most 64 allowed");
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c == 0x7f)
      m.fail("name", "'" + printable(name) + "' holds a control character at position " + std::to_string(i) +
                         ": the name must be printable, on one line");
  }
}

// Dotted paths from the top of a file ("limits.command_timeout_s").
std::vector<std::string> split_path(const std::string& dotted) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  for (std::size_t dot; (dot = dotted.find('.', at)) != std::string::npos; at = dot + 1) parts.push_back(dotted.substr(at, dot - at));
  parts.push_back(dotted.substr(at));
  return parts;
}

// The section holding parts[0 .. n-1] (never assigned: YAML::Node's operator= writes into the tree).
ConfigMap section(ConfigMap& cur, const std::vector<std::string>& parts, std::size_t i, std::size_t n) {
  if (i == n) return cur;
  ConfigMap next = cur.map(parts[i]);
  return section(next, parts, i + 1, n);
}

bool file_gives(ConfigMap& root, const std::string& dotted) {
  const auto parts = split_path(dotted);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i)
    if (!section(root, parts, 0, i).has(parts[i])) return false;
  return section(root, parts, 0, parts.size() - 1).has(parts.back());
}

// Fails at the first of `keys` the file gives, so that a cross-field message points at a line the
// user wrote (when every one is a default, at the innermost section there is).
[[noreturn]] void fail_at_first(ConfigMap& root, const std::vector<std::string>& keys, const std::string& what) {
  std::string chosen = keys.front();
  for (const std::string& k : keys)
    if (file_gives(root, k)) {
      chosen = k;
      break;
    }
  const auto parts = split_path(chosen);
  section(root, parts, 0, parts.size() - 1).fail(parts.back(), what);
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The checks between fields: each value may be in range on its own and the robot still unable to
// work. In a scenario file (`scenario`), only the relations it touches are checked, at its keys.
void check_consistency(ConfigMap& root, const RobotConfig& cfg, bool scenario) {
  auto check = [&](bool ok, const std::vector<std::string>& keys, const std::string& what) {
    if (ok) return;
    if (scenario) {
      bool touched = false;
      for (const std::string& k : keys) touched = touched || file_gives(root, k);
      if (!touched) return;
    }
    fail_at_first(root, keys, what);
  };
  const double tc = 1.0 / cfg.control_loop.rate_hz;
  const double tb = 1.0 / cfg.base_io_loop.rate_hz;
  // A command is replaced every control period and looked at every base I/O period: its age there
  // reaches a control period plus a base I/O period in normal running, so the timeout needs margin.
  const double min_timeout = 2 * tc + tb;
  check(cfg.safety.command_timeout_s >= min_timeout, {"limits.command_timeout_s", "loops.control.rate_hz", "loops.base_io.rate_hz"},
        "limits.command_timeout_s " + num(cfg.safety.command_timeout_s) + " s can never be met with a control loop at " + num(cfg.control_loop.rate_hz) +
            " Hz and base I/O at " + num(cfg.base_io_loop.rate_hz) +
            " Hz: every command would time out before the next arrives; it must be at least two control periods plus one base "
            "I/O period (" + num(min_timeout) + " s)");
  const double fastest = std::max(cfg.control_loop.rate_hz, cfg.base_io_loop.rate_hz);
  check(cfg.sim.physics_rate_hz >= fastest, {"sim.physics_rate_hz", "loops.control.rate_hz", "loops.base_io.rate_hz"},
        "sim.physics_rate_hz " + num(cfg.sim.physics_rate_hz) + " is below the control and base I/O loops' " + num(fastest) +
            " Hz: the simulated base would move less often than it is commanded and read; physics runs at least at the loop rates");
  const double wheel_mps = cfg.base.max_wheel_rate_radps * cfg.base.wheel_radius_m;
  check(cfg.limits.max_speed_mps <= wheel_mps, {"limits.max_speed_mps", "base.max_wheel_rate_radps", "base.wheel_radius_m"},
        "limits.max_speed_mps " + num(cfg.limits.max_speed_mps) + " is more than the wheels can reach: base.max_wheel_rate_radps " +
            num(cfg.base.max_wheel_rate_radps) + " x base.wheel_radius_m " + num(cfg.base.wheel_radius_m) + " = " + num(wheel_mps) +
            " m/s");
  check(cfg.limits.max_reverse_speed_mps <= cfg.limits.max_speed_mps, {"limits.max_reverse_speed_mps", "limits.max_speed_mps"},
        "limits.max_reverse_speed_mps " + num(cfg.limits.max_reverse_speed_mps) + " is more than the forward limit max_speed_mps " +
            num(cfg.limits.max_speed_mps) + " (reverse is the slower, blind direction)");
  // Turning on the spot, the wheels run at +-wheel_mps: yaw rate 2 wheel_mps / separation.
  const double wheel_yaw = 2.0 * wheel_mps / cfg.base.wheel_separation_m;
  check(cfg.limits.max_yaw_rate_radps <= wheel_yaw, {"limits.max_yaw_rate_radps", "base.max_wheel_rate_radps", "base.wheel_separation_m"},
        "limits.max_yaw_rate_radps " + num(cfg.limits.max_yaw_rate_radps) +
            " is more than the wheels can turn the base: 2 x max_wheel_rate_radps x wheel_radius_m / wheel_separation_m = " +
            num(wheel_yaw) + " rad/s (on the spot)");
  check(cfg.safety.max_speed_mps >= cfg.limits.max_speed_mps, {"limits.safety_max_speed_mps", "limits.max_speed_mps"},
        "limits.safety_max_speed_mps " + num(cfg.safety.max_speed_mps) + " is below max_speed_mps " + num(cfg.limits.max_speed_mps) +
            ": the supervisor would stop the robot in normal motion");
  check(cfg.safety.max_yaw_rate_radps >= cfg.limits.max_yaw_rate_radps, {"limits.safety_max_yaw_rate_radps", "limits.max_yaw_rate_radps"},
        "limits.safety_max_yaw_rate_radps " + num(cfg.safety.max_yaw_rate_radps) + " is below max_yaw_rate_radps " +
            num(cfg.limits.max_yaw_rate_radps) + ": the supervisor would stop the robot in normal motion");
  if (scenario) return;
  // Priorities, highest first: control and base I/O, the IMU loop (base I/O - 4, device I/O), the
  // pipelines (loops.pipelines), housekeeping and the recorder (the watchdog path). 0 is the normal
  // scheduler, below every SCHED_FIFO priority.
  const int b = cfg.base_io_loop.priority;
  const int imu = imu_loop_priority(cfg.base_io_loop);
  const int p = cfg.pipelines.priority;
  const std::string imu_text = "the IMU loop runs at " + std::to_string(imu) + ": loops.base_io.priority - 4, at least 1 (0 when base I/O is 0)";
  check(b > imu, {"loops.base_io.priority"},
        "loops.base_io.priority " + std::to_string(b) + " is not above the pipelines and the IMU loop (" + imu_text +
            "): base I/O must preempt them; use at least 2");
  check(cfg.control_loop.priority > imu, {"loops.control.priority", "loops.base_io.priority"},
        "loops.control.priority " + std::to_string(cfg.control_loop.priority) + " is not above the pipelines and the IMU loop (" +
            imu_text + "): the control loop must preempt them");
  check(p == 0 || p < imu, {"loops.pipelines.priority", "loops.base_io.priority"},
        "loops.pipelines.priority " + std::to_string(p) + " is not below the IMU loop (" + imu_text +
            "): a pipeline must never delay device I/O; 0 (the default) is the normal scheduler");
  check(cfg.housekeeping_loop.priority < p || cfg.housekeeping_loop.priority == 0, {"loops.housekeeping.priority", "loops.pipelines.priority"},
        "loops.housekeeping.priority " + std::to_string(cfg.housekeeping_loop.priority) + " is not below the pipelines (loops.pipelines.priority " +
            std::to_string(p) + "): housekeeping runs under every pipeline (0, the default, is the normal scheduler)");
}

void read_mission(ConfigMap m, RobotConfig& cfg, bool required) {
  cfg.mission.pass_tolerance_m = m.number("pass_tolerance_m", cfg.mission.pass_tolerance_m, 0.01, 10);
  cfg.mission.goal_tolerance_m = m.number("goal_tolerance_m", cfg.mission.goal_tolerance_m, 0.005, 5);
  const bool on_truth = cfg.mission_driven_on == MissionDrive::GroundTruth;
  const std::string drive = m.string("driven_on", on_truth ? "ground_truth" : "odometry", {"odometry", "ground_truth"});
  if (m.has("driven_on")) cfg.mission_driven_on_file = m.file();
  cfg.mission_driven_on = drive == "ground_truth" ? MissionDrive::GroundTruth : MissionDrive::Odometry;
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
  // Without --duration a lockstep run ends with the mission, or after this (a mission that is blocked).
  s.time_limit_s = m.number("time_limit_s", s.time_limit_s, 1, 86400);
  auto& mp = s.base.model;
  mp.motor_time_constant_s = m.number("motor_time_constant_s", mp.motor_time_constant_s, 0, 2);
  mp.max_wheel_accel_radps2 = m.number("max_wheel_accel_radps2", mp.max_wheel_accel_radps2, 0.1, 1e4);
  mp.wheel_slip_std = m.number("wheel_slip_std", mp.wheel_slip_std, 0, 0.5);
  read_sim_errors(m, mp.errors);  // wheel radius / track width errors, turn slip (sim_error_config.cpp)
  mp.encoder_counts_per_rev = static_cast<double>(
      m.integer("encoder_counts_per_rev", static_cast<std::int64_t>(mp.encoder_counts_per_rev), 16, 1000000000));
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
  std::vector<ConfigMap> resets = m.maps("reset_events", 100);
  if (!resets.empty()) s.reset_events.clear();
  for (ConfigMap& e : resets) {
    sim::ResetEvent ev;
    ev.at_s = e.required_number("at_s", 0, kBig);
    e.finish();
    s.reset_events.push_back(ev);
  }
  m.finish();
}
// On a robot with real drives nothing may silently come from the simulator: its e-stop is never
// pressed and its IMU and cameras see a world that is not there.
std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

void check_real_devices(ConfigMap& root, const RobotConfig& cfg) {
  if (cfg.base.driver == "sim") return;
  if (!root.has("safety_io"))
    root.fail("safety_io", "required with base.driver " + cfg.base.driver +
                               ": the robot's e-stop and motor-enable lines (driver: gpio); without it the e-stop would be the "
                               "simulator's, which is never pressed");
  if (cfg.drivers.safety_driver != "gpio")
    root.map("safety_io").fail("driver", "must be gpio with base.driver " + cfg.base.driver + " (the simulated e-stop is never pressed)");
  // The drives' supervision of robotd must allow for the base I/O loop that feeds it.
  const double base_period_s = 1.0 / cfg.base_io_loop.rate_hz;
  const auto& w = cfg.drivers.wheels;
  if (w.rpdo_timeout_s < 3 * base_period_s)
    root.map("canopen").fail("rpdo_timeout_s", "must be at least three base I/O periods (" + short_number(3 * base_period_s) + " s at " +
                                                   short_number(cfg.base_io_loop.rate_hz) +
                                                   " Hz): RPDOs come once a cycle, and one late cycle must not stop the drives");
  if (w.master_heartbeat_period_s < base_period_s)
    root.map("canopen").fail("master_heartbeat_period_s", "is shorter than the base I/O period (" + short_number(base_period_s) +
                                                              " s), which sends it");
  if (cfg.drivers.hil) return;  // a HIL run's sensors are simulated by design
  const struct {
    const char* key;
    bool enabled;
  } sensors[] = {{"mono_camera", cfg.sensors.mono.enabled && cfg.drivers.sensors.mono.simulated()},
                 {"forward_camera", cfg.sensors.forward.enabled && cfg.drivers.sensors.forward.simulated()},
                 {"stereo", cfg.sensors.stereo.enabled && cfg.drivers.sensors.stereo.simulated()},
                 {"tof", cfg.sensors.tof.enabled && cfg.drivers.sensors.tof.simulated()},
                 {"imu", cfg.sensors.imu.enabled}};
  for (const auto& s : sensors)
    if (s.enabled)
      root.map("sensors").map(s.key).fail("enabled", std::string("a simulated ") + s.key +
                                                          " on a robot with real drives: name its driver (imu: driver xsens; "
                                                          "cameras: driver aravis, v4l2, dc1394, bumblebee2 or sr3000) or set enabled: false");
}

// What follows from base: the simulated base's geometry and saturation, the odometry's geometry and
// glitch threshold (after the robot file, and again after a scenario that sets base:).
void derive_from_base(RobotConfig& cfg) {
  auto& mp = cfg.sim.base.model;
  mp.wheel_radius_m = cfg.base.wheel_radius_m;
  mp.wheel_separation_m = cfg.base.wheel_separation_m;
  mp.max_wheel_rate_radps = cfg.base.max_wheel_rate_radps * 1.25;
  cfg.sim.base.seed = cfg.sim.seed;
  cfg.odometry.wheel_radius_m = cfg.base.wheel_radius_m;
  cfg.odometry.wheel_separation_m = cfg.base.wheel_separation_m;
  cfg.odometry.max_wheel_step_rad = cfg.base.max_wheel_rate_radps * 2.0;  // 2 s of full speed in one step
}
}  // namespace

RobotConfig load_robot_config(const std::string& file) {
  ConfigMap root(load_yaml_file(file), file, "");
  RobotConfig cfg;
  cfg.source_file = file;

  {
    ConfigMap m = root.map("robot", true);
    cfg.robot_name = m.required_string("name");
    check_robot_name(m, cfg.robot_name);
    cfg.scenario = m.string("scenario", cfg.scenario);
    if (const std::string why = scenario_name_problem(cfg.scenario); !why.empty()) m.fail("scenario", why);
    m.finish();
  }
  {
    ConfigMap m = root.map("base", true);
    cfg.base.driver = m.required_string("driver", {"sim", "cia402"});
    cfg.base.wheel_radius_m = m.required_number("wheel_radius_m", 0.01, 2);
    cfg.base.wheel_separation_m = m.required_number("wheel_separation_m", 0.05, 5);
    cfg.base.max_wheel_rate_radps = m.number("max_wheel_rate_radps", cfg.base.max_wheel_rate_radps, 0.1, 1000);
    cfg.base.footprint_radius_m = m.number("footprint_radius_m", std::max(cfg.base.footprint_radius_m, 0.5 * cfg.base.wheel_separation_m + 0.05), 0.05, 5);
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
    cfg.safety.max_reverse_speed_mps = L.max_reverse_speed_mps * 1.1;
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
    // Used when a pipeline reports obstacles ahead (scene reconstruction): obstacle_guard.hpp.
    ConfigMap m = root.map("obstacle_stop");
    auto& o = cfg.safety.obstacle;
    cfg.obstacle_stop = m.boolean("enabled", cfg.obstacle_stop);
    o.stop_distance_m = m.number("stop_distance_m", o.stop_distance_m, 0.05, 5);
    o.decel_mps2 = m.number("decel_mps2", std::min(o.decel_mps2, cfg.limits.max_decel_mps2), 0.05, 20);
    o.timeout_s = m.number("timeout_s", o.timeout_s, 0.05, 10);
    o.blind_speed_mps = m.number("blind_speed_mps", o.blind_speed_mps, 0, 10);
    m.finish();
  }
  {
    // A pipeline that steers (person following, teach and repeat) must refresh its command this often.
    ConfigMap m = root.map("steering");
    cfg.steering_timeout_s = m.number("timeout_s", cfg.steering_timeout_s, 0.02, 5);
    m.finish();
  }
  {
    ConfigMap m = root.map("odometry");
    cfg.odometry.slip_variance_per_m = m.number("slip_variance_per_m", cfg.odometry.slip_variance_per_m, 0, 1);
    m.finish();
  }
  cfg.network = read_network_config(root.map("network"), cfg.network);
  read_mission(root.map("mission"), cfg, /*required=*/false);
  {
    ConfigMap m = root.map("loops");
    cfg.control_loop = read_loop(m, "control", cfg.control_loop, 1000);
    cfg.base_io_loop = read_loop(m, "base_io", cfg.base_io_loop, 1000);
    cfg.housekeeping_loop = read_loop(m, "housekeeping", cfg.housekeeping_loop, 100);
    {
      ConfigMap pm = m.map("pipelines");
      cfg.pipelines = read_placement(pm, cfg.pipelines);
      pm.finish();
    }
    m.finish();
  }
  {
    ConfigMap m = root.map("supervisor");
    cfg.watchdog_check_s = m.number("watchdog_check_s", cfg.watchdog_check_s, 0.05, 60);
    m.finish();
  }
  read_sim(root.map("sim"), cfg);
  read_sensors(root.map("sensors"), cfg.sensors, &cfg.drivers.sensors);
  read_driver_sections(root, cfg.base.driver, cfg.drivers);
  check_real_devices(root, cfg);
  {
    ConfigMap m = root.map("estimators");
    cfg.tof_odometry = m.boolean("tof_odometry", cfg.tof_odometry);
    cfg.scene_reconstruction = m.boolean("scene_reconstruction", cfg.scene_reconstruction);
    cfg.person_following = m.boolean("person_following", cfg.person_following);
    read_arm_tracking(m, cfg);
    m.finish();
  }
  root.finish();
  check_consistency(root, cfg, /*scenario=*/false);
  derive_from_base(cfg);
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
    if (const std::string why = scenario_name_problem(base); !why.empty()) root.fail("extends", why);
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
  if (root.has("world_additions") && base.empty()) root.fail("world_additions", "only a scenario that extends another adds to its world");
  read_world_additions(root.map("world_additions"), cfg.world);
  {
    // A scenario may stand for a faster simulated base (teach_repeat_repeat_fast: wheels to 24 rad/s,
    // so that the repeat can run at 1.8 m/s). Real drives are rated in the robot file, not in a
    // scenario: with any other base.driver (a HIL run's CiA 402 drives) a scenario's base is refused.
    ConfigMap m = root.map("base");
    if (root.has("base") && cfg.base.driver != "sim")
      root.fail("base", "a scenario may change only the simulated base (base.driver sim); this robot's base.driver is " + cfg.base.driver +
                            ", whose drives are rated in its robot file");
    cfg.base.max_wheel_rate_radps = m.number("max_wheel_rate_radps", cfg.base.max_wheel_rate_radps, 0.1, 1000);
    m.finish();
  }
  {
    // A scenario may set the robot's speed limit (e.g. the corridor run at 0.6 m/s).
    ConfigMap m = root.map("limits");
    cfg.limits.max_speed_mps = m.number("max_speed_mps", cfg.limits.max_speed_mps, 0.01, 10);
    cfg.safety.max_speed_mps = std::max(cfg.safety.max_speed_mps, cfg.limits.max_speed_mps * 1.1);
    // And let it back up (follow: the follower backs off a person who comes nearer than it wants).
    cfg.limits.max_reverse_speed_mps = m.number("max_reverse_speed_mps", cfg.limits.max_reverse_speed_mps, 0, 10);
    cfg.safety.max_reverse_speed_mps = std::max(cfg.safety.max_reverse_speed_mps, cfg.limits.max_reverse_speed_mps * 1.1);
    m.finish();
  }
  {
    // A scenario built to exercise an estimator may switch it on (corridor_blocked: the obstacle stop).
    ConfigMap m = root.map("estimators");
    cfg.scene_reconstruction = m.boolean("scene_reconstruction", cfg.scene_reconstruction);
    cfg.person_following = m.boolean("person_following", cfg.person_following);
    read_arm_tracking(m, cfg);
    m.finish();
  }
  if (root.has("lighting")) read_lighting(root, cfg.world.lighting);  // replaces the base world's lighting
  root.finish();
  check_consistency(root, cfg, /*scenario=*/true);
  derive_from_base(cfg);
}
}  // namespace

void apply_scenario(RobotConfig& cfg, const std::string& scenario_file) { apply_scenario_file(cfg, scenario_file, 0); }

}  // namespace robot::app
