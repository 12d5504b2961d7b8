#include "app/replay/replay_run.hpp"

#include <cmath>

#include "app/replay/replay_base_device.hpp"
#include "app/report/json_writer.hpp"
#include "app/robotd/base_io_loop.hpp"
#include "app/robotd/control_loop.hpp"
#include "app/runtime/lockstep_executor.hpp"

namespace robot::app {

namespace {
// Samples the odometry estimate at the ground-truth times, for the ATE.
class TruthComparer final : public runtime::LoopBody {
 public:
  TruthComparer(const std::vector<TruthPose>& truth, hal::Mailbox<ControlSnapshot>& snaps) : truth_(truth), snaps_(snaps) {}
  void step(hal::timestamp_ns now) noexcept override {
    snaps_.read(snap_);
    while (next_ < truth_.size() && truth_[next_].timestamp_ns <= now) {
      const TruthPose& t = truth_[next_++];
      const double e2 = std::pow(snap_.odom_pose.x_m - t.x_m, 2) + std::pow(snap_.odom_pose.y_m - t.y_m, 2);
      sum_sq_ += e2;
      ++n_;
      last_error_ = std::sqrt(e2);
    }
  }
  double ate() const { return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : -1.0; }
  double last_error() const { return n_ ? last_error_ : -1.0; }
  const ControlSnapshot& snapshot() const { return snap_; }

 private:
  const std::vector<TruthPose>& truth_;
  hal::Mailbox<ControlSnapshot>& snaps_;
  ControlSnapshot snap_{};
  std::size_t next_ = 0;
  double sum_sq_ = 0, last_error_ = 0;
  std::uint64_t n_ = 0;
};
}  // namespace

ReplayResult replay(const RobotConfig& cfg_in, const ReplayLog& log) {
  RobotConfig cfg = cfg_in;
  cfg.waypoints.clear();  // the recording cannot be steered: the controller just holds still
  if (!log.truth.empty()) cfg.sim.base.start = {log.truth.front().x_m, log.truth.front().y_m, log.truth.front().yaw_rad};

  hal::SimClock clock(log.first_ns);
  ReplayBaseDevice base(log.wheels, clock);
  base.configure();
  base.activate();
  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<ControlSnapshot> snaps;
  BaseIoLoop base_io(base, wheels, commands, cfg.safety.command_timeout_s);
  ControlLoop control(cfg, wheels, commands, snaps, nullptr);
  TruthComparer compare(log.truth, snaps);

  runtime::LoopConfig bc, cc, tc;
  bc.name = "base_io";
  bc.rate_hz = cfg.base_io_loop.rate_hz;
  cc.name = "control";
  cc.rate_hz = cfg.control_loop.rate_hz;
  tc.name = "truth";
  tc.rate_hz = cfg.control_loop.rate_hz;
  runtime::LoopRunner rb(base_io, bc), rc(control, cc), rt(compare, tc);
  runtime::LockstepExecutor exec(clock);
  exec.add(rb);
  exec.add(rc);
  exec.add(rt);
  std::atomic<bool> stop{false};
  exec.run_until(log.last_ns + hal::from_seconds(0.05), stop);

  ReplayResult r;
  r.duration_s = hal::to_seconds(log.last_ns - log.first_ns);
  r.wheel_samples = log.wheels.size();
  r.imu_samples = log.imu.size();
  r.images = log.images;
  r.readings_used = base.counters()[2].get();
  r.readings_skipped = base.counters()[1].get();
  const ControlSnapshot& s = compare.snapshot();
  r.odometry_distance_m = s.odom_distance_m;
  r.final_x_m = s.odom_pose.x_m;
  r.final_y_m = s.odom_pose.y_m;
  r.final_yaw_rad = s.odom_pose.yaw_rad;
  if (!log.truth.empty()) {
    const TruthPose& t = log.truth.back();
    r.odometry_final_error_m = std::hypot(s.odom_pose.x_m - t.x_m, s.odom_pose.y_m - t.y_m);
    r.odometry_ate_m = compare.ate();
  }
  r.control_allocations_after_warmup = rc.stats().allocations_after_warmup;
  r.truncated = log.truncated;
  return r;
}

std::string replay_json(const ReplayLog& log, const ReplayResult& r) {
  JsonWriter j;
  j.begin_object().value("file", log.path).value("truncated", r.truncated).value("duration_s", r.duration_s);
  j.value("wheel_samples", r.wheel_samples).value("wheel_readings_used", r.readings_used);
  j.value("wheel_readings_skipped", r.readings_skipped).value("imu_samples", r.imu_samples).value("images", r.images);
  j.value("odometry_distance_m", r.odometry_distance_m);
  if (r.odometry_final_error_m >= 0) j.value("odometry_final_error_m", r.odometry_final_error_m); else j.null("odometry_final_error_m");
  if (r.odometry_ate_m >= 0) j.value("odometry_ate_m", r.odometry_ate_m); else j.null("odometry_ate_m");
  j.begin_object("final_pose").value("x_m", r.final_x_m).value("y_m", r.final_y_m).value("yaw_rad", r.final_yaw_rad).end_object();
  j.end_object();
  std::string s = j.line();
  return s;
}

}  // namespace robot::app
