// robot: offline tools that run robotd's library code on files.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "app/report/json_writer.hpp"
#include "app/replay/replay_run.hpp"
#include "app/robot/mcap_info.hpp"
#include "app/robot/sim_preview.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"
#include "app/tof/tof_odometry_run.hpp"
#if ROBOT_WITH_RECONSTRUCT
#include "app/reconstruct/reconstruct_command.hpp"
#endif
#include "app/track_arm/track_arm_command.hpp"
#include "app/robot/hil_twins_command.hpp"
#include "app/robot/reset_command.hpp"
#include "app/robot/rt_check_command.hpp"
#include "app/robot/diff_command.hpp"
#include "app/robot/devices_command.hpp"
#include "app/tof/tof_plot.hpp"
#if ROBOT_WITH_PATH_FOLLOWING
#include "app/path_following/path_following_commands.hpp"
#endif
#if ROBOT_WITH_CALIBRATE
#include "app/calibrate/calibrate_command.hpp"
#endif
#if ROBOT_WITH_MOVING_OBJECTS_TOOLS
#include "app/moving_objects/moving_objects_commands.hpp"
#endif
#include "hal_sim/world/world_builder.hpp"

namespace {

const char* kUsage =
    "usage: robot <subcommand> [ARGS] [--json]\n"
    "  check-config FILE   validate a robot configuration file (exit 2 if it is wrong)\n"
    "  sim SCENARIO [--seconds S] [--seed N] [--out FILE.mcap] [--preview OUT.png]\n"
    "                      run a scenario in lockstep; record every sensor and ground truth to MCAP,\n"
    "                      and/or write a contact sheet of what the sensors see\n"
    "  info FILE.mcap      channels, message counts, rates, time range; says if the file was cut off\n"
    "  replay FILE.mcap    run the recorded wheel readings through robotd's base I/O and control loops\n"
    "                      (lockstep) and compare the odometry with the recorded ground truth\n"
    "  tof-odometry FILE.mcap [--out TRAJ.tum] [--plot TRAJ.png] [--frames FRAMES.csv]\n"
    "                      [--no-wheels] [--no-camera]\n"
    "                      ToF ego-motion on a recording, camera only and fused with the IMU (and the\n"
    "                      wheels), against ground truth\n"
    "  reconstruct FILE.mcap [--map MAP.png] [--cloud POINTS.ply] [--scenario NAME]\n"
    "  reconstruct --images DIR --poses FILE --calib FILE [--cloud POINTS.ply]\n"
    "                      hybrid monocular scene reconstruction and obstacle map on the mono camera,\n"
    "                      beside its baselines and OpenCV's pyramidal LK; or on a KITTI-format folder\n"
    "  track-arm FILE.mcap --arm N [--model FILE] [--link-length-error F] [--initial-error-deg D]\n"
    "            [--plot P.png] [--out DIR]\n"
    "                      model-based tracking of a recorded arm's joint angles (EKF, rendered\n"
    "                      templates, SSD search, occlusion) against the recorded truth\n"
    "  hil-twins --socket PATH [--nodes 1,2] [--log FILE.csv] [--seconds S]\n"
    "                      CiA 402 drive twins in their own process on a CAN bus over a UNIX socket\n"
    "  reset [--socket PATH] operator reset of the running robotd (latched e-stop or drive fault)\n"
    "  devices [--json]    cameras, ToF camera, serial ports and CAN interfaces on this machine, with\n"
    "                      the robot-file lines for each\n"
    "  diff A.mcap B.mcap [--channel TOPIC] [--plot OUT.png]\n"
    "                      two recordings compared channel by channel (exit 0 same, 1 different)\n"
    "  rt-check [SCENARIO | --config HIL.yaml] [--seconds S] [--load quiet|busy|both]\n"
    "                      robotd's loop lateness beside a bare clock_nanosleep loop, quiet and loaded\n"
    "  calibrate --images 'GLOB' [--right 'GLOB'] --board 9x6 --square M [--out FILE.yaml] [--corners P.png]\n"
    "                      chessboard calibration of a camera or a stereo pair (OpenCV calib3d)\n"
    "  homography IMG_A IMG_B [--method two_pass|ransac|lmeds|least_squares] [--model M] [--opencv]\n"
    "                      ego-motion homography between two frames (corners, pyramidal LK, robust fit)\n"
    "  stereo LEFT RIGHT [--max-disparity D] [--out disp.png]   dense disparity of a rectified pair\n"
    "  detect-motion VIDEO|DIR|FILE.mcap [--out annotated.mp4|DIR]   moving objects, per-frame detections\n"
    "  teach IMAGES_OR_MCAP --map DIR [--calib KITTI_CALIB] [--topic T]\n"
    "                      visual teach: key-image map from an image folder or a recorded camera\n"
    "  repeat IMAGES_OR_MCAP --map DIR [--start-node N] [--topic T]\n"
    "                      visual repeat: localisation and steering along a map\n"
    "  map-info DIR [--plot OUT.png]                  a key-image map's summary and its key-image poses\n"
    "With --json the last line of stdout is one JSON object.\n";

int check_config(const std::string& file, bool json) {
  using robot::app::JsonWriter;
  try {
    const robot::app::RobotConfig cfg = robot::app::load_robot_config(file);
    if (json) {
      JsonWriter j;
      j.begin_object().value("file", file).value("valid", true).value("robot", cfg.robot_name)
          .value("driver", cfg.base.driver).value("waypoints", static_cast<std::uint64_t>(cfg.waypoints.size()))
          .value("control_rate_hz", cfg.control_loop.rate_hz).end_object();
      std::string s = j.line();
      std::printf("%s\n", s.c_str());
    } else {
      std::printf("%s: ok (robot '%s', base driver '%s', control at %.0f Hz)\n", file.c_str(), cfg.robot_name.c_str(),
                  cfg.base.driver.c_str(), cfg.control_loop.rate_hz);
    }
    return 0;
  } catch (const robot::app::ConfigError& e) {
    std::fprintf(stderr, "robot: %s\n", e.what());
    if (json) std::printf("{\"file\": %s, \"valid\": false, \"error\": %s}\n", JsonWriter::escape(file).c_str(),
                          JsonWriter::escape(e.what()).c_str());
    return 2;
  }
}

// Advances the simulation second by second, with a progress bar when stdout is a terminal.
void run_with_progress(robot::app::RobotSystem& sys, double seconds) {
  const bool tty = isatty(STDOUT_FILENO) != 0;
  std::atomic<bool> stop{false};
  double done = 0;
  while (done < seconds - 1e-9) {
    const double step = std::min(1.0, seconds - done);
    sys.advance_lockstep(step, stop);
    done += step;
    if (tty) {
      const int filled = static_cast<int>(40 * done / seconds);
      std::printf("\r[%.*s%*s] %5.1f / %.1f s", filled, "########################################", 40 - filled, "", done, seconds);
      std::fflush(stdout);
    }
  }
  if (tty) std::printf("\n");
}

int sim(const std::string& scenario, double seconds, long long seed, const std::string& preview, const std::string& out) {
  if (preview.empty() && out.empty()) {
    std::fprintf(stderr, "robot sim: give --out FILE.mcap and/or --preview OUT.png\n");
    return 2;
  }
  robot::app::RobotConfig cfg;
  try {
    cfg = robot::app::load_sim_config(scenario);
  } catch (const robot::app::ConfigError& e) {
    std::fprintf(stderr, "robot: %s\n", e.what());
    return 2;
  }
  if (seed >= 0) cfg.sim.seed = cfg.sim.base.seed = static_cast<std::uint64_t>(seed);
  if (!preview.empty()) {
    // The preview reads the cameras itself; each estimator pipeline is its camera's one reader and
    // would take the frames (a scenario may switch one on): they are off for a preview.
    cfg.tof_odometry = cfg.scene_reconstruction = cfg.person_following = cfg.arm_tracking = false;
  }
  robot::app::RunOptions opt;
  opt.print_status = false;
  opt.duration_s = seconds;
  opt.record_path = out;
  try {
    robot::app::RobotSystem sys(cfg, opt);
    const std::string err = sys.start_devices();
    if (!err.empty()) {
      std::fprintf(stderr, "robot sim: device start-up failed: %s\n", err.c_str());
      return 1;
    }
    if (!preview.empty()) {
      const std::string perr = robot::app::write_sim_preview(sys, seconds, preview);
      if (!perr.empty()) {
        std::fprintf(stderr, "robot sim: %s\n", perr.c_str());
        return 1;
      }
      std::printf("robot sim: %s preview written to %s\n", scenario.c_str(), preview.c_str());
    } else {
      run_with_progress(sys, seconds);
    }
    const robot::app::RunOutcome outcome = sys.finish_run();
    if (!out.empty()) {
      if (!outcome.recording_error.empty()) {
        std::fprintf(stderr, "robot sim: recording: %s\n", outcome.recording_error.c_str());
        return 1;
      }
      std::printf("robot sim: %s, %.1f s, seed %llu: %llu messages written to %s\n", scenario.c_str(), seconds,
                  static_cast<unsigned long long>(cfg.sim.seed), static_cast<unsigned long long>(outcome.recorded_messages), out.c_str());
    }
    return 0;
  } catch (const robot::sim::WorldError& e) {
    std::fprintf(stderr, "robot: scenario '%s': %s\n", scenario.c_str(), e.what());
    return 2;
  } catch (const robot::app::ConfigError& e) {  // what the robot's wiring refuses (e.g. two pipelines steering)
    std::fprintf(stderr, "robot: %s\n", e.what());
    return 2;
  }
}

int tof_odometry(const std::string& file, const std::string& out, const std::string& plot, const std::string& frames_csv,
                 bool no_wheels, bool no_camera, bool json) {
  robot::app::TofRecording recording;
  std::string err = robot::app::load_tof_recording(file, recording);
  if (!err.empty()) {
    std::fprintf(stderr, "robot tof-odometry: %s\n", err.c_str());
    return 2;
  }
  robot::app::TofRunOptions opt;
  opt.use_wheels = !no_wheels;
  opt.use_camera = !no_camera;
  try {  // the wheel geometry of the robot that recorded (the simulated one)
    const robot::app::RobotConfig cfg = robot::app::load_sim_config("");
    opt.wheel_radius_m = cfg.base.wheel_radius_m;
    opt.wheel_separation_m = cfg.base.wheel_separation_m;
  } catch (const robot::app::ConfigError& e) {
    std::fprintf(stderr, "robot: %s\n", e.what());
    return 2;
  }
  robot::app::TofRunResult r;
  err = robot::app::run_tof_odometry(recording, opt, r);
  if (!err.empty()) {
    std::fprintf(stderr, "robot tof-odometry: %s\n", err.c_str());
    return 2;
  }
  if (!out.empty() && !robot::app::write_tum(out, r, &err)) {
    std::fprintf(stderr, "robot tof-odometry: %s\n", err.c_str());
    return 1;
  }
  if (!frames_csv.empty() && !robot::app::write_frames_csv(frames_csv, r, &err)) {
    std::fprintf(stderr, "robot tof-odometry: %s\n", err.c_str());
    return 1;
  }
  if (!plot.empty() && !robot::app::write_tof_plot(plot, "ToF odometry: " + file.substr(file.find_last_of('/') + 1), r, &err)) {
    std::fprintf(stderr, "robot tof-odometry: %s\n", err.c_str());
    return 1;
  }
  std::printf("%s: %llu frames over %.1f s, %llu invalid registrations, %llu gaps; camera only ATE %.3f m (yaw %.2f deg), "
              "fused ATE %.3f m (yaw %.2f deg); %.2f ms per frame (median)\n",
              file.c_str(), static_cast<unsigned long long>(r.counters.frames), r.duration_s,
              static_cast<unsigned long long>(r.counters.invalid_registrations), static_cast<unsigned long long>(r.counters.gaps),
              r.camera_only.ate_m, r.camera_only.yaw_error_deg, r.fused.ate_m, r.fused.yaw_error_deg, r.ms_per_frame_median);
  if (json) std::printf("%s\n", robot::app::tof_run_json(recording, r).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Subcommands with flags of their own.
  if (argc > 1 && std::string(argv[1]) == "hil-twins") return robot::app::hil_twins_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "reset") return robot::app::reset_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "rt-check") return robot::app::rt_check_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "diff") return robot::app::diff_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "devices") return robot::app::devices_command(argc - 1, argv + 1);
#if ROBOT_WITH_RECONSTRUCT
  if (argc > 1 && std::string(argv[1]) == "reconstruct") return robot::app::reconstruct_command(argc - 1, argv + 1);
#endif
  if (argc > 1 && std::string(argv[1]) == "track-arm") return robot::app::track_arm_command(argc - 1, argv + 1);
#if ROBOT_WITH_PATH_FOLLOWING
  if (argc > 1 && std::string(argv[1]) == "teach") return robot::app::teach_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "repeat") return robot::app::repeat_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "map-info") return robot::app::map_info_command(argc - 1, argv + 1);
#endif
#if ROBOT_WITH_MOVING_OBJECTS_TOOLS
  if (argc > 1 && std::string(argv[1]) == "homography") return robot::app::homography_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "stereo") return robot::app::stereo_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "detect-motion") return robot::app::detect_motion_command(argc - 1, argv + 1);
#endif
#if ROBOT_WITH_CALIBRATE
  if (argc > 1 && std::string(argv[1]) == "calibrate") return robot::app::calibrate_command(argc - 1, argv + 1);
#endif
  bool json = false;
  std::string sub;
  std::string positional;
  std::string preview;
  std::string out_file;
  std::string plot_file;
  std::string frames_file;
  bool no_wheels = false, no_camera = false;
  double seconds = 6.0;
  long long seed = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "robot: %s needs a value\n", flag);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--json") json = true;
    else if (a == "--preview") preview = value("--preview");
    else if (a == "--out") out_file = value("--out");
    else if (a == "--plot") plot_file = value("--plot");
    else if (a == "--frames") frames_file = value("--frames");
    else if (a == "--no-wheels") no_wheels = true;
    else if (a == "--no-camera") no_camera = true;
    else if (a == "--seconds") {
      const std::string v = value("--seconds");
      char* end = nullptr;
      seconds = std::strtod(v.c_str(), &end);
      if (!end || *end || !(seconds > 0) || seconds > 1e6) { std::fprintf(stderr, "robot: --seconds: '%s' is not a positive number\n", v.c_str()); return 2; }
    } else if (a == "--seed") {
      const std::string v = value("--seed");
      char* end = nullptr;
      seed = std::strtoll(v.c_str(), &end, 10);
      if (!end || *end || seed < 0) { std::fprintf(stderr, "robot: --seed: '%s' is not a non-negative integer\n", v.c_str()); return 2; }
    }
    else if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    else if (sub.empty()) sub = a;
    else if (positional.empty()) positional = a;
    else { std::fprintf(stderr, "robot: unexpected argument '%s'\n%s", a.c_str(), kUsage); return 2; }
  }
  if (sub == "sim") {
    if (positional.empty()) { std::fprintf(stderr, "robot: sim needs a SCENARIO\n"); return 2; }
    return sim(positional, seconds, seed, preview, out_file);
  }
  if (sub == "replay") {
    if (positional.empty()) { std::fprintf(stderr, "robot: replay needs a FILE.mcap\n"); return 2; }
    robot::app::ReplayLog log;
    const std::string err = robot::app::load_replay_log(positional, log);
    if (!err.empty()) { std::fprintf(stderr, "robot replay: %s\n", err.c_str()); return 2; }
    robot::app::RobotConfig cfg;
    try {
      cfg = robot::app::load_sim_config("");
    } catch (const robot::app::ConfigError& e) {
      std::fprintf(stderr, "robot: %s\n", e.what());
      return 2;
    }
    const robot::app::ReplayResult r = robot::app::replay(cfg, log);
    if (json) {
      std::printf("%s\n", robot::app::replay_json(log, r).c_str());
    } else {
      std::printf("%s: %.1f s, %llu wheel readings replayed; odometry travelled %.2f m, final error %.3f m, ATE %.3f m%s\n",
                  positional.c_str(), r.duration_s, static_cast<unsigned long long>(r.readings_used), r.odometry_distance_m,
                  r.odometry_final_error_m, r.odometry_ate_m, r.truncated ? " (truncated recording)" : "");
    }
    return 0;
  }
  if (sub == "tof-odometry") {
    if (positional.empty()) { std::fprintf(stderr, "robot: tof-odometry needs a FILE.mcap\n"); return 2; }
    return tof_odometry(positional, out_file, plot_file, frames_file, no_wheels, no_camera, json);
  }
  if (sub == "info") {
    if (positional.empty()) { std::fprintf(stderr, "robot: info needs a FILE.mcap\n"); return 2; }
    return robot::app::mcap_info(positional, json);
  }
  if (sub == "check-config") {
    if (positional.empty()) { std::fprintf(stderr, "robot: check-config needs a FILE\n"); return 2; }
    return check_config(positional, json);
  }
  // The subcommands that need OpenCV reach here only when this build was made without it.
  for (const char* needs_opencv : {"reconstruct", "calibrate", "homography", "stereo", "detect-motion", "teach", "repeat", "map-info"}) {
    if (sub == needs_opencv) {
      std::fprintf(stderr, "robot %s: not in this build: it needs OpenCV, which this build was made without (the cross build leaves it "
                   "out: README, \"Cross builds\"); run it on a machine with the native build\n", sub.c_str());
      return 2;
    }
  }
  std::fprintf(stderr, "robot: %s\n%s", sub.empty() ? "missing subcommand" : ("unknown subcommand '" + sub + "'").c_str(), kUsage);
  return 2;
}
