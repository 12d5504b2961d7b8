#include "app/robotd/run_report.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "app/report/json_writer.hpp"
#include "app/robotd/trajectory_plot.hpp"
#include "app/runtime/alloc_counter.hpp"

namespace robot::app {

namespace {

// Rounds to `decimals` places so that the shortest representation is short ("6.1", not "6.1000000000000005").
double round_to(double v, int decimals) {
  const double f = std::pow(10.0, decimals);
  return std::round(v * f) / f;
}

// Ground truth of the footprint touching walls, boxes, movers or people (null without a simulator).
void collision_section(JsonWriter& j, const RobotSystem& sys) {
  const sim::CollisionStats* st = sys.physics_runner() ? &sys.sensors().collisions().stats() : nullptr;
  if (!st || st->checks == 0) {
    j.null("collisions");
    j.null("collision");
    return;
  }
  j.value("collisions", st->contacts);
  j.begin_object("collision");
  j.value("contacts", st->contacts);
  j.value("contact_s", round_to(st->contact_s, 3));
  if (st->min_clearance_m < 1e8) j.value("min_clearance_m", round_to(st->min_clearance_m, 4));
  else j.null("min_clearance_m");  // nothing in the world to touch
  if (st->first_contact_s >= 0) {
    j.value("first_contact_s", round_to(st->first_contact_s, 3));
    j.value("first_contact_with", st->first_contact_with);
  } else {
    j.null("first_contact_s");
    j.null("first_contact_with");
  }
  j.value("footprint_radius_m", sys.sensors().collisions().params().footprint_radius_m);
  // People who stopped for the robot in their way (their waits are why a crossing was no contact).
  const sim::YieldStats& y = sys.sensors().yielding().stats();
  j.value("pedestrian_waits", y.waits);
  j.value("pedestrian_wait_s", round_to(y.wait_s, 3));
  j.end_object();
}

// The safety supervisor's obstacle stop, when a pipeline fed it (null otherwise).
void obstacle_stop_section(JsonWriter& j, const RobotSystem& sys, const ControlSnapshot& snap) {
  if (!sys.obstacle_feed().claimed() || !sys.config().obstacle_stop) {
    j.null("obstacle_stop");
    return;
  }
  const control::SafetyCounters& c = snap.safety;
  const double period_s = 1.0 / sys.config().control_loop.rate_hz;
  j.begin_object("obstacle_stop");
  j.value("fed_by", sys.obstacle_feed().owner());
  j.value("stop_distance_m", sys.config().safety.obstacle.stop_distance_m);
  j.value("stops", c.obstacle_stops);
  j.value("limited_s", round_to(static_cast<double>(c.obstacle_limited_cycles) * period_s, 3));
  j.value("blind_s", round_to(static_cast<double>(c.obstacle_blind_cycles) * period_s, 3));
  if (c.obstacle_min_clearance_m < 1e8) j.value("min_reported_clearance_m", round_to(c.obstacle_min_clearance_m, 3));
  else j.null("min_reported_clearance_m");
  // The true gap that was left (the footprint to the nearest thing), from the simulator.
  const sim::CollisionStats* st = sys.physics_runner() ? &sys.sensors().collisions().stats() : nullptr;
  if (st && st->checks > 0 && st->min_clearance_m < 1e8) j.value("true_min_clearance_m", round_to(st->min_clearance_m, 3));
  else j.null("true_min_clearance_m");
  // The gap ahead where the robot came to rest: the stopping distance to what it stopped for.
  if (st) {
    j.value("halts", st->halts);
    if (st->min_gap_ahead_at_halt_m < 1e8) j.value("true_gap_ahead_at_halt_min_m", round_to(st->min_gap_ahead_at_halt_m, 3));
    else j.null("true_gap_ahead_at_halt_min_m");
    if (st->last_gap_ahead_at_halt_m >= 0) j.value("true_gap_ahead_at_last_halt_m", round_to(st->last_gap_ahead_at_halt_m, 3));
    else j.null("true_gap_ahead_at_last_halt_m");
    if (st->halts > 0) j.value("last_halt_facing", st->last_halt_facing);
    else j.null("last_halt_facing");
  } else {
    for (const char* k : {"halts", "true_gap_ahead_at_halt_min_m", "true_gap_ahead_at_last_halt_m", "last_halt_facing"}) j.null(k);
  }
  j.end_object();
}

void loop_section(JsonWriter& j, const char* key, const runtime::LoopRunner& r, ExecutionMode mode) {
  const runtime::LoopStats& s = r.stats();
  j.begin_object(key);
  j.value("rate_hz", round_to(s.measured_rate_hz(r.config().rate_hz), 3));
  j.value("nominal_rate_hz", r.config().rate_hz);
  j.value("cycles", s.cycles);
  j.value("late_p50_us", s.lateness.percentile_us(0.50));
  j.value("late_p99_us", s.lateness.percentile_us(0.99));
  j.value("late_p999_us", s.lateness.percentile_us(0.999));
  j.value("late_max_us", s.lateness.max_us());
  j.value("skipped_periods", s.skipped_periods);
  j.value("warmup_cycles", r.config().warmup_cycles);
  j.value("allocations_during_warmup", s.allocations_during_warmup);
  j.value("allocations_after_warmup", s.allocations_after_warmup);
  if (mode == ExecutionMode::Realtime) {  // wall-clock costs exist only on the wall clock
    j.value("step_p50_us", s.step_duration.percentile_us(0.50));
    j.value("step_p99_us", s.step_duration.percentile_us(0.99));
    j.value("step_max_us", s.step_duration.max_us());
  }
  j.end_object();
}


// Each registered pipeline: its loops' sections and its own, null when it does not run.
void pipeline_sections(JsonWriter& j, const RobotSystem& sys, const HousekeepingLoop& hk, const std::string& report_dir) {
  const auto& registry = pipeline_registry();
  const ReportView view{hk.has_truth() ? &hk.truth() : nullptr, hk.has_truth() ? &sys.trajectory() : nullptr, report_dir,
                        sys.sensors().context().start_ns};
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const Pipeline* p = sys.pipelines()[i].get();
    for (const char* loop : registry[i].loop_names) {
      const std::string key = std::string(loop) + "_loop";
      const runtime::LoopRunner* r = p ? sys.find_loop(loop) : nullptr;
      if (r) loop_section(j, key.c_str(), *r, sys.options().mode);
      else j.null(key.c_str());
    }
    if (p) {
      p->report(j, view);
    } else {
      for (const char* key : registry[i].report_keys) j.null(key);
    }
  }
}

// A device's own counters under `key`, with the driver's name: the per-driver figures (for the
// CiA 402 drives sync_sent, tpdo_missed, faults, ...; for the MTi samples, checksum_errors, ...).
void device_section(JsonWriter& j, const char* key, const hal::Device* d) {
  if (!d) {
    j.null(key);
    return;
  }
  j.begin_object(key);
  j.value("driver", d->name());
  for (const hal::NamedCounter& c : d->counters()) j.value(c.name, c.get());
  j.end_object();
}
void network_section(JsonWriter& j, const RobotSystem& sys) {
  // The live view and the ROS 2 link: null when neither runs (off by default).
  const bridge::LiveBus* bus = sys.live_bus();
  if (!bus) {
    j.null("network");
    return;
  }
  j.begin_object("network");
  j.value("messages_offered", bus->offered());
  j.value("messages_dropped", bus->dropped());  // a server's queue was full: it fell behind
  if (const TeleopInput* t = sys.teleop()) {
    j.value("teleop_commands", t->received());
    j.value("teleop_refused_other_operator", t->refused());
    j.value("teleop_operator_changes", t->operators());
  } else {
    j.null("teleop_commands");
    j.null("teleop_refused_other_operator");
    j.null("teleop_operator_changes");
  }
  for (const auto& s : sys.live_servers()) {
    j.begin_object(s->name());
    s->write_report(j);
    j.end_object();
  }
  j.end_object();
}

}  // namespace

std::string run_report_json(const RobotSystem& sys, const RunOutcome& outcome, const std::string& report_dir) {
  const RobotConfig& cfg = sys.config();
  const HousekeepingLoop& hk = sys.housekeeping();
  const ControlSnapshot& snap = hk.snapshot();
  const bool lockstep = sys.options().mode == ExecutionMode::Lockstep;

  JsonWriter j;
  j.begin_object();
  j.value("schema_version", 1);
  j.value("robot", cfg.robot_name);
  j.value("scenario", cfg.scenario);
  j.value("mode", lockstep ? "lockstep" : "realtime");
  j.value("seed", cfg.sim.seed);
  j.value("sim_time_s", round_to(outcome.sim_time_s, 6));
  j.value("stopped_by_signal", outcome.stopped_by_signal);

  j.value("hardware", runs_on_hardware(cfg));
  if (sys.options().replay) j.value("replay", sys.options().replay->path()); else j.null("replay");
  if (const ReplayRecording* rec = sys.options().replay) {
    // What the replay could not give the loops: no safety lines recorded, messages that did not decode.
    j.value("replay_safety_inputs", !rec->log().inputs.empty());
    j.value("replay_malformed_messages", rec->log().malformed);
  }
  // Every figure with "truth" in it needs the simulator; on the robot they are null and the
  // odometry's own figures stand in (distance_travelled_m, final_goal_error_odom_m).
  j.value("ground_truth", hk.has_truth());
  j.begin_array("loops");
  for (const runtime::LoopRunner* l : sys.loops()) j.value(static_cast<const char*>(nullptr), l->config().name);
  j.end_array();
  const control::Waypoint final_wp = cfg.waypoints.empty() ? control::Waypoint{} : cfg.waypoints.back();
  if (hk.has_truth()) {
    const sim::GroundTruth& gt = hk.truth();
    j.value("distance_travelled_m", gt.distance_m);
    j.value("final_goal_error_m", std::hypot(gt.pose.x_m - final_wp.x_m, gt.pose.y_m - final_wp.y_m));
    j.value("odometry_final_error_m", std::hypot(gt.pose.x_m - snap.odom_pose.x_m, gt.pose.y_m - snap.odom_pose.y_m));
    j.value("odometry_final_heading_error_deg", std::remainder(snap.odom_pose.yaw_rad - gt.pose.yaw_rad, 2 * M_PI) * 180.0 / M_PI);
  } else {
    j.value("distance_travelled_m", snap.odom_distance_m);
    j.null("final_goal_error_m");
    j.null("odometry_final_error_m");
    j.null("odometry_final_heading_error_deg");
  }
  collision_section(j, sys);
  obstacle_stop_section(j, sys, snap);
  j.value("final_goal_error_odom_m", std::hypot(snap.odom_pose.x_m - final_wp.x_m, snap.odom_pose.y_m - final_wp.y_m));
  j.value("odometry_position_sigma_m", snap.odom_position_sigma_m);

  j.begin_object("mission");
  j.value("waypoints", static_cast<std::uint64_t>(snap.waypoints_total));
  j.value("waypoints_reached", static_cast<std::uint64_t>(snap.waypoint_index));
  j.value("complete", snap.mission_done);
  if (snap.mission_done && snap.mission_done_ns > 0)
    j.value("time_s", round_to(hal::to_seconds(snap.mission_done_ns - sys.control_runner().stats().first_cycle_ns), 6));
  else
    j.null("time_s");
  // Who steered: "waypoints" (the mission) or the pipeline that claimed the steering.
  j.value("steered_by", sys.steering().claimed() ? sys.steering().owner() : std::string("waypoints"));
  j.value("steering_timeouts", snap.steering_timeouts);
  j.value("steering_rejected", snap.steering_rejected);
  j.end_object();

  loop_section(j, "control_loop", sys.control_runner(), sys.options().mode);
  loop_section(j, "base_io_loop", sys.base_io_runner(), sys.options().mode);
  if (sys.physics_runner()) loop_section(j, "sim_physics_loop", *sys.physics_runner(), sys.options().mode);
  else j.null("sim_physics_loop");
  loop_section(j, "housekeeping_loop", sys.housekeeping_runner(), sys.options().mode);
  if (sys.imu_runner()) loop_section(j, "imu_loop", *sys.imu_runner(), sys.options().mode); else j.null("imu_loop");
  if (sys.hil_runner()) loop_section(j, "hil_twin_loop", *sys.hil_runner(), sys.options().mode); else j.null("hil_twin_loop");
  // mission.driven_on: ground_truth: the simulated operator's loop (its allocations are claimed zero too).
  if (const runtime::LoopRunner* r = sys.find_loop("truth_driver")) loop_section(j, "truth_driver_loop", *r, sys.options().mode);
  else j.null("truth_driver_loop");
  pipeline_sections(j, sys, hk, report_dir);
  j.value("hil", cfg.drivers.hil);
  device_section(j, "base", &sys.devices().base_device());
  device_section(j, "imu", sys.devices().imu_device());
  device_section(j, "safety_io", sys.device_set().inputs);  // the inputs the loop read (on replay: the recorded ones)
  // The camera roles fed by real drivers (sensors.<role>.driver), with their drivers' counters.
  j.begin_object("camera_drivers");
  for (const auto& [role, dev] : sys.devices().cameras().devices()) device_section(j, role, dev);
  j.end_object();

  j.begin_object("allocation_counting");
  j.value("active", runtime::allocation_counting_active());
  j.value("counts_malloc", runtime::malloc_counting_active());
  j.end_object();

  j.begin_object("safety");
  j.value("state", control::to_string(snap.safety_state));
  j.value("command_timeouts", snap.safety.timeouts);
  j.value("estops", snap.safety.estops);
  j.value("drive_faults", snap.safety.drive_faults);
  j.value("clamped_commands", snap.safety.clamped);
  j.value("wheel_feedback_timeouts", snap.wheel_feedback_timeouts);
  j.value("resets_requested", snap.resets_requested);
  j.value("resets_accepted", snap.resets_accepted);
  j.value("resets_refused", snap.resets_refused);
  j.value("last_reset_refusal", snap.last_reset_refusal);
  j.value("motor_enable", snap.motor_enable);
  j.value("motor_enable_drops", snap.motor_enable_drops);
  j.value("enable_switch", snap.enable_switch);
  if (snap.estop_to_standstill_s >= 0) j.value("estop_to_standstill_s", round_to(snap.estop_to_standstill_s, 4));
  else j.null("estop_to_standstill_s");
  j.value("estop_speed_mps", round_to(snap.estop_speed_mps, 3));
  j.end_object();

  j.begin_object("base_io");
  const BaseIoCounters& bc = sys.base_io().counters();
  j.value("readings", bc.readings);
  j.value("no_data", bc.no_data);
  j.value("read_errors", bc.read_errors);
  j.value("write_errors", bc.write_errors);
  j.value("stale_commands", bc.stale_commands);
  j.end_object();

  j.begin_object("sensors");
  {
    for (const hal::Device* d : sys.sensors().devices()) {
      j.begin_object(d->name());
      for (const hal::NamedCounter& c : d->counters()) j.value(c.name, c.get());
      j.end_object();
    }
  }
  j.end_object();

  network_section(j, sys);
  j.value("watchdog_stalls", hk.watchdog_stalls());
  j.value("trajectory_samples_overwritten", sys.trajectory().overwritten());
  // Rounded to 0.01 MB (a few pages): page-level noise between identical runs is not information.
  if (hk.rss_mb_sampled() >= 0) j.value("rss_mb_after_10s", round_to(hk.rss_mb_sampled(), 2)); else j.null("rss_mb_after_10s");
  j.value("rss_mb_at_end", round_to(outcome.rss_mb_at_end, 2));
  j.value("memory_locked", outcome.memory_lock_warning.empty() && sys.options().lock_memory);
  j.value("zero_command_sent_at_stop", outcome.zero_command_sent);
  j.end_object();
  return j.str();
}

std::string write_run_report(const std::string& dir, const RobotSystem& sys, const RunOutcome& outcome) {
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) return "cannot create " + dir + ": " + std::strerror(errno);
  const std::string json_path = dir + "/report.json";
  {
    std::ofstream f(json_path, std::ios::binary | std::ios::trunc);
    f << run_report_json(sys, outcome, dir);
    if (!f) return "cannot write " + json_path;
  }
  std::string err;
  if (!write_trajectory_plot(dir + "/trajectory.png", sys.config(), sys.trajectory(), &err)) return err;
  return {};
}

}  // namespace robot::app
