// robotd: the robot controller. One process, fixed-rate loops; see DESIGN.md section 3.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "app/replay/replay_recording.hpp"
#include "app/robotd/sim_config.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/run_report.hpp"
#include "app/robotd/stop_signals.hpp"
#include "hal_sim/world/world_builder.hpp"

// Runs before every library constructor and before main: from here on a SIGTERM waits for the
// signal thread instead of killing robotd half-started.
extern "C" void robotd_block_signals() { robot::app::block_signals_early(); }
__attribute__((section(".preinit_array"), used)) static void (*const kBlockSignalsEarly)() = robotd_block_signals;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitConfig = 2;

const char* kUsage =
    "usage: robotd --sim [SCENARIO] | --config FILE | --replay FILE.mcap | --version\n"
    "              [--duration S] [--seed N] [--report DIR] [--record FILE.mcap] [--realtime] [--quiet]\n"
    "              [--foxglove [ADDR:]PORT] [--ros2 [DOMAIN]]\n"
    "  --sim [SCENARIO]  simulated robot (app/config/sim.yaml) on the lockstep clock\n"
    "  --config FILE     the robot described by FILE, on the wall clock with real-time threads\n"
    "  --replay FILE     feed a recording's sensor messages through the loops on the lockstep clock\n"
    "  --duration S      stop after S seconds (sim: default = when the mission is done)\n"
    "  --seed N          simulator seed (same seed: same run, bit for bit)\n"
    "  --report DIR      write DIR/report.json and DIR/trajectory.png\n"
    "  --teach DIR       record a visual teach-and-repeat map into DIR while the mission drives\n"
    "  --repeat DIR      follow the map in DIR with the forward camera (no waypoints, no odometry)\n"
    "  --realtime        run the simulation (or a replay, at recorded speed) on the wall clock with real threads\n"
    "  --quiet           no live status line\n"
    "  --foxglove [ADDR:]PORT  serve the live view to Foxglove (WebSocket; ADDR default 127.0.0.1)\n"
    "  --ros2 [DOMAIN]   publish the robot's topics to ROS 2 over DDS (domain default 0)\n"
    "  --control-socket PATH  where `robot reset` reaches this robotd (default with --config:\n"
    "                    $RUNTIME_DIRECTORY/control.sock, $XDG_RUNTIME_DIR/robotd.sock or /tmp/robotd-UID.sock)\n"
    "  SIGUSR1           operator reset request, as `robot reset`\n"
    "exit: 0 ok, 1 runtime fault, 2 configuration error\n";

struct Args {
  bool sim = false;
  std::string scenario;
  std::string config_file;
  double duration_s = 0;
  bool have_seed = false;
  unsigned long long seed = 0;
  std::string report_dir;
  std::string teach_dir, repeat_dir;
  std::string record_file;
  std::string replay_file;
  bool realtime = false;
  bool quiet = false;
  std::string control_socket;
  std::string foxglove;  // [ADDR:]PORT, or empty
  bool ros2 = false;
  std::string ros2_domain;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::fprintf(stderr, "robotd: %s\n%s", what.c_str(), kUsage);
  std::exit(kExitConfig);
}

double parse_double(const char* flag, const char* s) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (!end || *end != '\0' || !(v > 0) || v > 1e7) usage_error(std::string(flag) + ": '" + s + "' is not a positive number of seconds");
  return v;
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) usage_error(std::string(flag) + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(kExitOk);
    } else if (arg == "--version") {
      // The project version and the architecture it was built for (a cross-built package says so).
      std::printf("robotd %s (%s)\n", ROBOT_VERSION, ROBOT_TARGET_ARCH);
      std::exit(kExitOk);
    } else if (arg == "--sim") {
      a.sim = true;
      if (i + 1 < argc && argv[i + 1][0] != '-') a.scenario = argv[++i];
    } else if (arg == "--config") {
      a.config_file = next("--config");
    } else if (arg == "--duration") {
      a.duration_s = parse_double("--duration", next("--duration"));
    } else if (arg == "--seed") {
      const char* s = next("--seed");
      char* end = nullptr;
      a.seed = std::strtoull(s, &end, 10);
      if (!end || *end != '\0' || s[0] == '-') usage_error(std::string("--seed: '") + s + "' is not a non-negative integer");
      a.have_seed = true;
    } else if (arg == "--report") {
      a.report_dir = next("--report");
    } else if (arg == "--teach") {
      a.teach_dir = next("--teach");
    } else if (arg == "--repeat") {
      a.repeat_dir = next("--repeat");
    } else if (arg == "--replay") {
      a.replay_file = next("--replay");
    } else if (arg == "--record") {
      a.record_file = next("--record");
    } else if (arg == "--realtime") {
      a.realtime = true;
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (arg == "--foxglove") {
      a.foxglove = next("--foxglove");
    } else if (arg == "--ros2") {
      a.ros2 = true;
      if (i + 1 < argc && argv[i + 1][0] != '-') a.ros2_domain = argv[++i];
    } else if (arg == "--control-socket") {
      a.control_socket = next("--control-socket");
    } else {
      usage_error("unknown argument '" + arg + "'");
    }
  }
  if (static_cast<int>(a.sim) + static_cast<int>(!a.config_file.empty()) + static_cast<int>(!a.replay_file.empty()) != 1)
    usage_error("give exactly one of --sim, --config FILE or --replay FILE.mcap");
  return a;
}

void apply_network_flags(const Args& args, robot::app::RobotConfig& cfg) {
  if (!args.foxglove.empty()) robot::app::apply_foxglove_flag(cfg.network, args.foxglove);
  if (args.ros2) robot::app::apply_ros2_flag(cfg.network, args.ros2_domain);
}

// A recording's sensors through every loop and pipeline that would have read them, on the lockstep
// clock, with the robot the recording names (/robotd/run_info: its scenario and seed), so that a
// simulated run replays bit for bit. The recording cannot be steered: the controller holds still.
int run_replay(const Args& args, const std::atomic<bool>& stop) {
  // The recording stays mapped while it replays: writing the new one over it (the same file, a
  // hard link, a symlink) would cut the mapping from under the replay.
  struct stat in_st{}, out_st{};
  if (!args.record_file.empty() && ::stat(args.replay_file.c_str(), &in_st) == 0 && ::stat(args.record_file.c_str(), &out_st) == 0 &&
      in_st.st_dev == out_st.st_dev && in_st.st_ino == out_st.st_ino) {
    std::fprintf(stderr, "robotd: replay: --record %s is the recording being replayed (%s): give another file\n",
                 args.record_file.c_str(), args.replay_file.c_str());
    return kExitConfig;
  }
  robot::app::ReplayRecording recording;
  std::string err = recording.open(args.replay_file);
  if (!err.empty()) {
    std::fprintf(stderr, "robotd: replay: %s\n", err.c_str());
    return kExitConfig;
  }
  const robot::recording::RunInfo& info = recording.run_info();
  const bool same_robot = recording.has_run_info() && info.simulated;
  robot::app::RobotConfig cfg;
  try {
    cfg = robot::app::load_sim_config(same_robot ? info.scenario : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robotd: replay: %s names scenario '%s': %s\n", args.replay_file.c_str(), info.scenario.c_str(), e.what());
    return kExitConfig;
  }
  if (same_robot) cfg.sim.seed = info.seed;
  cfg.waypoints.clear();
  cfg.mission_driven_on = robot::app::MissionDrive::Odometry;  // nor driven on its truth (mission.driven_on)
  // Teach again from a recorded teach drive, or repeat a map against a recorded repeat drive.
  cfg.teach_map_dir = args.teach_dir;
  cfg.repeat_map_dir = args.repeat_dir;
  try {
    if (!args.teach_dir.empty() && !args.repeat_dir.empty()) throw std::runtime_error("--teach and --repeat exclude each other");
    apply_network_flags(args, cfg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robotd: configuration error: %s\n", e.what());
    return kExitConfig;
  }
  const auto& truth = recording.log().truth;
  if (!same_robot && !truth.empty()) cfg.sim.base.start = {truth.front().x_m, truth.front().y_m, truth.front().yaw_rad};
  robot::app::RunOptions opt;
  // Lockstep: as fast as the CPU allows, bit for bit; --realtime: at recorded speed on real threads.
  opt.mode = args.realtime ? robot::app::ExecutionMode::Realtime : robot::app::ExecutionMode::Lockstep;
  opt.duration_s = robot::hal::to_seconds(recording.end_ns() - recording.time_origin_ns());
  opt.print_status = !args.quiet;
  opt.replay = &recording;
  opt.record_path = args.record_file;  // the pipelines' outputs (and the replayed wheels, odometry, truth)
  if (const std::string missing = robot::app::replay_missing_channel(recording, cfg); !missing.empty()) {
    std::fprintf(stderr, "robotd: replay: %s\n", missing.c_str());
    return kExitConfig;
  }
  try {
    robot::app::RobotSystem sys(cfg, opt);
    const std::string missing = sys.replay_missing_channel();
    if (!missing.empty()) {
      std::fprintf(stderr, "robotd: replay: %s\n", missing.c_str());
      return kExitConfig;
    }
    err = sys.start_devices();
    if (!err.empty()) {
      std::fprintf(stderr, "robotd: replay: %s\n", err.c_str());
      return kExitConfig;
    }
    std::fprintf(stderr, "robotd: replaying %s (%s%s, %.1f s)%s\n", args.replay_file.c_str(), same_robot ? "scenario " : "robot ",
                 same_robot ? info.scenario.c_str() : (recording.has_run_info() ? info.robot.c_str() : "unknown"), opt.duration_s,
                 recording.log().truncated ? ", cut off: up to its last complete chunk" : "");
    if (recording.log().inputs.empty())
      std::fprintf(stderr, "robotd: replay: %s has no /safety/inputs: the e-stop, enable and reset lines are not replayed\n",
                   args.replay_file.c_str());
    if (recording.log().malformed > 0)
      std::fprintf(stderr, "robotd: replay: %llu message(s) of %s did not decode and were skipped\n",
                   static_cast<unsigned long long>(recording.log().malformed), args.replay_file.c_str());
    const robot::app::RunOutcome out = sys.run(stop);
    std::fprintf(stderr, "robotd: replayed %.1f s of %s in %.2f s wall\n", out.sim_time_s, args.replay_file.c_str(), out.wall_time_s);
    if (!args.record_file.empty() && !out.recording_error.empty()) {
      std::fprintf(stderr, "robotd: recording: %s\n", out.recording_error.c_str());
      return kExitRuntime;
    }
    if (!args.report_dir.empty()) {
      err = robot::app::write_run_report(args.report_dir, sys, out);
      if (!err.empty()) {
        std::fprintf(stderr, "robotd: report: %s\n", err.c_str());
        return kExitRuntime;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robotd: replay: %s\n", e.what());
    return kExitRuntime;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // First, so that a stop request during start-up is honoured rather than killing the process.
  const std::atomic<bool>& stop = robot::app::install_stop_signals();
  const Args args = parse_args(argc, argv);
  if (!args.replay_file.empty()) return run_replay(args, stop);
  robot::app::RobotConfig cfg;
  try {
    if (args.sim) {
      cfg = robot::app::load_sim_config(args.scenario);
    } else {
      cfg = robot::app::load_robot_file(args.config_file);
      if (cfg.base.driver == "sim" && !cfg.drivers.hil) {
        std::fprintf(stderr,
                     "robotd: configuration error: %s: base.driver: 'sim' is the simulated base; --config runs a real robot "
                     "(every device with a real driver, or hil.enabled). Run a simulated robot with `robotd --sim`.\n",
                     args.config_file.c_str());
        return kExitConfig;
      }
    }
    if (args.have_seed) {
      cfg.sim.seed = args.seed;
      cfg.sim.base.seed = args.seed;
    }
    if (!args.teach_dir.empty() && !args.repeat_dir.empty()) throw std::runtime_error("--teach and --repeat exclude each other");
    cfg.teach_map_dir = args.teach_dir;
    cfg.repeat_map_dir = args.repeat_dir;
    apply_network_flags(args, cfg);
  } catch (const robot::app::ConfigError& e) {
    std::fprintf(stderr, "robotd: configuration error: %s\n", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robotd: configuration error: %s\n", e.what());
    return kExitConfig;
  }

  robot::app::RunOptions opt;
  const bool realtime = !args.sim || args.realtime;
  opt.mode = realtime ? robot::app::ExecutionMode::Realtime : robot::app::ExecutionMode::Lockstep;
  opt.duration_s = args.duration_s;
  opt.max_sim_time_s = cfg.sim.time_limit_s;
  opt.print_status = !args.quiet;
  opt.lock_memory = true;  // as on the robot: every page resident from start-up, none faulted in later
  opt.record_path = args.record_file;

  std::unique_ptr<robot::app::RobotSystem> system;
  try {
    system = std::make_unique<robot::app::RobotSystem>(cfg, opt);
  } catch (const robot::sim::WorldError& e) {
    std::fprintf(stderr, "robotd: configuration error: scenario '%s': %s\n", cfg.scenario.c_str(), e.what());
    return kExitConfig;
  } catch (const robot::app::ConfigError& e) {  // a pipeline's input (e.g. --repeat's map) is wrong
    std::fprintf(stderr, "robotd: configuration error: %s\n", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robotd: start-up failed: %s\n", e.what());
    return kExitRuntime;
  }
  try {
    robot::app::RobotSystem& sys = *system;
    const std::string dev_err = sys.start_devices();
    if (!dev_err.empty()) {
      std::fprintf(stderr, "robotd: device start-up failed: %s\n", dev_err.c_str());
      return kExitRuntime;
    }
    // The reset channel: on a robot (or HIL) by default; in a simulation only when asked for.
    const std::string control_socket =
        !args.control_socket.empty() ? args.control_socket : (args.sim ? std::string() : robot::app::default_control_socket_path());
    if (!control_socket.empty()) {
      const std::string err = sys.open_control_socket(control_socket);
      if (!err.empty()) std::fprintf(stderr, "robotd: warning: %s; `robot reset` cannot reach this robotd (SIGUSR1 still resets)\n", err.c_str());
    }
    for (const auto& srv : sys.live_servers())
      if (!srv->endpoint().empty()) std::fprintf(stderr, "robotd: %s: serving on %s\n", srv->name(), srv->endpoint().c_str());
    std::fprintf(stderr, "robotd: %s '%s' scenario '%s' seed %llu, %s\n", args.sim ? "simulating" : "running",
                 cfg.robot_name.c_str(), cfg.scenario.c_str(), static_cast<unsigned long long>(cfg.sim.seed),
                 realtime ? "real time" : "lockstep");
    const robot::app::RunOutcome out = sys.run(stop);
    if (!out.memory_lock_warning.empty()) std::fprintf(stderr, "robotd: warning: %s\n", out.memory_lock_warning.c_str());
    std::fprintf(stderr, "robotd: stopped after %.2f s (%s, %.2f s wall)%s; %s\n", out.sim_time_s,
                 realtime ? "wall clock" : "sim time", out.wall_time_s, out.stopped_by_signal ? " on signal" : "",
                 out.zero_command_sent ? "zero command sent to the base" : "WARNING: zero command could not be sent");
    if (!args.record_file.empty()) {
      if (!out.recording_error.empty()) {
        std::fprintf(stderr, "robotd: recording: %s\n", out.recording_error.c_str());
        return kExitRuntime;
      }
      std::fprintf(stderr, "robotd: recorded %llu messages to %s\n", static_cast<unsigned long long>(out.recorded_messages),
                   args.record_file.c_str());
    }
    if (!args.report_dir.empty()) {
      const std::string err = robot::app::write_run_report(args.report_dir, sys, out);
      if (!err.empty()) {
        std::fprintf(stderr, "robotd: report: %s\n", err.c_str());
        return kExitRuntime;
      }
      std::fprintf(stderr, "robotd: report written to %s/report.json\n", args.report_dir.c_str());
    }
    if (!out.device_fault.empty()) {
      std::fprintf(stderr, "robotd: runtime fault: %s\n", out.device_fault.c_str());
      return kExitRuntime;
    }
    return out.zero_command_sent ? kExitOk : kExitRuntime;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robotd: runtime fault: %s\n", e.what());
    return kExitRuntime;
  }
}
