#include "app/robot/rt_check_command.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/config/config_error.hpp"
#include "app/report/json_writer.hpp"
#include "app/robot/cpu_load.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"
#include "app/robotd/stop_signals.hpp"
#include "app/runtime/bare_loop.hpp"
#include "app/runtime/monotonic_sleep.hpp"

namespace robot::app {

namespace {
const char* kUsage =
    "usage: robot rt-check [SCENARIO | --config HIL.yaml] [--seconds S] [--load quiet|busy|both] [--json]\n"
    "  runs robotd's loops on the wall clock beside a bare clock_nanosleep loop at the control loop's\n"
    "  rate, priority and CPU, quiet and/or with a busy thread on every core (S seconds each, default 60),\n"
    "  and compares their wake-up lateness. Targets: quiet control p99 <= 1.5x the bare loop's; loaded\n"
    "  control max <= 2x the bare loop's and no skipped period. Needs SCHED_FIFO rights to mean anything.\n";

constexpr double kQuietP99Target = 1.5;
constexpr double kLoadedMaxTarget = 2.0;

struct Figures {
  std::uint64_t cycles = 0;
  std::uint64_t skipped = 0;
  double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
};

Figures figures(const runtime::LatenessHistogram& h, std::uint64_t cycles, std::uint64_t skipped) {
  return {cycles, skipped, h.percentile_us(0.5), h.percentile_us(0.99), h.percentile_us(0.999), h.max_us()};
}

Figures figures(const runtime::LoopRunner& r) { return figures(r.stats().lateness, r.stats().cycles, r.stats().skipped_periods); }

struct Phase {
  std::string load;
  int busy_threads = 0;
  Figures control, base_io, bare;
  bool bare_realtime = true;
  std::string bare_warning;
  int robotd_warnings = 0;
  double p99_ratio() const { return control.p99_us / bare.p99_us; }
  double max_ratio() const { return control.max_us / bare.max_us; }
};

// One run of the loops with the reference beside them; the load (if any) runs throughout.
std::string run_phase(const RobotConfig& cfg, double seconds, bool loaded, const std::atomic<bool>& stop, Phase& out) {
  out.load = loaded ? "busy" : "quiet";
  CpuLoad load;
  if (loaded) out.busy_threads = load.start();
  RunOptions opt;
  opt.mode = ExecutionMode::Realtime;
  opt.duration_s = seconds;
  opt.print_status = false;
  opt.lock_memory = true;
  RobotSystem sys(cfg, opt);
  const std::string err = sys.start_devices();
  if (!err.empty()) return "device start-up failed: " + err;
  // The loops start half a second from now (every thread set up, the load settled); the bare loop
  // wakes half a control period after each control deadline, so the two never queue behind each
  // other and each sees only what the rest of the machine does to it.
  const hal::timestamp_ns start = runtime::monotonic_now() + 500 * hal::kNsPerMs;
  sys.set_realtime_start(start);
  const runtime::BareLoopSpec spec{cfg.control_loop.rate_hz, cfg.control_loop.priority, cfg.control_loop.cpu};
  const hal::duration_ns half_period = sys.control_runner().config().phase_ns + static_cast<hal::duration_ns>(0.5e9 / spec.rate_hz);
  auto bare = std::make_unique<runtime::BareLoopResult>();
  std::thread reference([&] { runtime::run_bare_loop(spec, start + half_period, start + hal::from_seconds(seconds), *bare, &stop); });
  const RunOutcome outcome = sys.run(stop);
  reference.join();
  out.control = figures(sys.control_runner());
  out.base_io = figures(sys.base_io_runner());
  out.bare = figures(bare->lateness, bare->cycles, bare->skipped_periods);
  out.bare_realtime = bare->setup_ok;
  out.bare_warning = bare->message;
  out.robotd_warnings = outcome.realtime_warnings;
  return {};
}

void write_figures(JsonWriter& j, const char* key, const Figures& f) {
  j.begin_object(key);
  j.value("cycles", f.cycles).value("skipped_periods", f.skipped);
  j.value("late_p50_us", f.p50_us).value("late_p99_us", f.p99_us).value("late_p999_us", f.p999_us).value("late_max_us", f.max_us);
  j.end_object();
}

void print_figures(const char* name, const Figures& f) {
  std::printf("  %-8s cycles %7llu  skipped %3llu  late p50 %6.0f  p99 %6.0f  p99.9 %6.0f  max %7.0f us\n", name,
              static_cast<unsigned long long>(f.cycles), static_cast<unsigned long long>(f.skipped), f.p50_us, f.p99_us, f.p999_us,
              f.max_us);
}
}  // namespace

int rt_check_command(int argc, char** argv) {
  std::string scenario, config_file, load = "both";
  double seconds = 60;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (a == "--json") {
      json = true;
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--config" || a == "--seconds" || a == "--load") {
      const char* v = next();
      if (!v) {
        std::fprintf(stderr, "robot rt-check: %s needs a value\n%s", a.c_str(), kUsage);
        return 2;
      }
      if (a == "--config") config_file = v;
      if (a == "--load") load = v;
      if (a == "--seconds") {
        char* end = nullptr;
        seconds = std::strtod(v, &end);
        if (end == v || *end != '\0' || !(seconds >= 1 && seconds <= 3600)) {
          std::fprintf(stderr, "robot rt-check: --seconds '%s': give a number of seconds from 1 to 3600\n", v);
          return 2;
        }
      }
    } else if (!a.empty() && a[0] != '-' && scenario.empty()) {
      scenario = a;
    } else {
      std::fprintf(stderr, "robot rt-check: unexpected argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (load != "quiet" && load != "busy" && load != "both") {
    std::fprintf(stderr, "robot rt-check: --load '%s': quiet, busy or both\n", load.c_str());
    return 2;
  }
  if (!scenario.empty() && !config_file.empty()) {
    std::fprintf(stderr, "robot rt-check: give a scenario or --config, not both\n");
    return 2;
  }
  RobotConfig cfg;
  try {
    cfg = config_file.empty() ? load_sim_config(scenario) : load_robot_file(config_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot rt-check: %s\n", e.what());
    return 2;
  }
  if (runs_on_hardware(cfg)) {
    // It would drive the real base through the mission, unattended: measure on the robot with
    // `robotd --config ... --report DIR` (report.json gives every loop's lateness) instead.
    std::fprintf(stderr, "robot rt-check: %s drives real hardware; rt-check runs only the simulated robot or a HIL file\n",
                 config_file.c_str());
    return 2;
  }

  // SIGINT/SIGTERM end the phase under way; what was measured so far is reported (interrupted).
  const std::atomic<bool>& stop = install_stop_signals();
  std::vector<Phase> phases;
  for (const bool loaded : {false, true}) {
    if ((loaded && load == "quiet") || (!loaded && load == "busy")) continue;
    if (stop.load()) break;
    if (!json) std::fprintf(stderr, "robot rt-check: %s, %.0f s ...\n", loaded ? "busy thread on every core" : "quiet", seconds);
    Phase p;
    std::string err;
    try {
      err = run_phase(cfg, seconds, loaded, stop, p);
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (!err.empty()) {
      std::fprintf(stderr, "robot rt-check: %s\n", err.c_str());
      return 1;
    }
    phases.push_back(std::move(p));
  }

  bool meets = true;
  for (const Phase& p : phases) {
    if (p.load == "quiet") meets = meets && p.p99_ratio() <= kQuietP99Target;
    if (p.load == "busy") meets = meets && p.max_ratio() <= kLoadedMaxTarget && p.control.skipped == 0;
  }
  const bool fifo = !phases.empty() && phases.front().bare_realtime && cfg.control_loop.priority > 0;
  if (json) {
    JsonWriter j;
    j.begin_object();
    j.value("robot", cfg.robot_name).value("config", config_file.empty() ? std::string("sim.yaml") : config_file);
    j.value("hil", cfg.drivers.hil).value("interrupted", stop.load());
    j.value("scenario", cfg.scenario).value("seconds", seconds).value("cpus", static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
    j.value("control_rate_hz", cfg.control_loop.rate_hz).value("control_priority", cfg.control_loop.priority);
    j.value("sched_fifo", fifo);
    j.begin_array("phases");
    for (const Phase& p : phases) {
      j.begin_object();
      j.value("load", p.load).value("busy_threads", p.busy_threads).value("robotd_warnings", p.robotd_warnings);
      write_figures(j, "control", p.control);
      write_figures(j, "base_io", p.base_io);
      write_figures(j, "bare", p.bare);
      j.value("p99_ratio", p.p99_ratio()).value("max_ratio", p.max_ratio());
      j.end_object();
    }
    j.end_array();
    j.value("quiet_p99_target", kQuietP99Target).value("loaded_max_target", kLoadedMaxTarget).value("meets_targets", meets);
    j.end_object();
    std::string s = j.line();
    std::printf("%s\n", s.c_str());
  } else {
    if (stop.load()) std::printf("robot rt-check: interrupted: the figures cover the time measured\n");
    std::printf("robot rt-check: robot '%s'%s, scenario '%s', control at %.0f Hz, SCHED_FIFO %d%s, %.0f s per phase\n", cfg.robot_name.c_str(),
                cfg.drivers.hil ? " (HIL: real drivers on twins)" : "", cfg.scenario.c_str(), cfg.control_loop.rate_hz, cfg.control_loop.priority, fifo ? "" : " (REFUSED: normal scheduling, figures mean little)",
                seconds);
    for (const Phase& p : phases) {
      std::printf("%s (%d busy threads):\n", p.load.c_str(), p.busy_threads);
      print_figures("control", p.control);
      print_figures("base_io", p.base_io);
      print_figures("bare", p.bare);
      std::printf("  control / bare: p99 %.2fx, max %.2fx\n", p.p99_ratio(), p.max_ratio());
    }
    std::printf("targets (quiet p99 <= %.1fx; loaded max <= %.1fx, no skipped period): %s\n", kQuietP99Target, kLoadedMaxTarget,
                meets ? "met" : "NOT met");
  }
  for (const Phase& p : phases)
    if (!p.bare_realtime) std::fprintf(stderr, "robot rt-check: warning: bare loop: %s\n", p.bare_warning.c_str());
  return 0;
}

}  // namespace robot::app
