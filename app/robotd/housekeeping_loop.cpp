#include "app/robotd/housekeeping_loop.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/report/process_memory.hpp"

namespace robot::app {

HousekeepingLoop::HousekeepingLoop(const HousekeepingOptions& opt, hal::Mailbox<ControlSnapshot>& snapshots,
                                   hal::Mailbox<sim::GroundTruth>* truth, TrajectoryLog& log, SdNotifier& notifier)
    : opt_(opt), snapshots_(snapshots), truth_in_(truth), log_(log), notifier_(notifier) {}

void HousekeepingLoop::step(hal::timestamp_ns now) noexcept {
  if (start_ns_ < 0) {
    start_ns_ = now;
    next_status_ns_ = now + hal::kNsPerS;
    next_watchdog_ns_ = now + hal::from_seconds(opt_.watchdog_check_s);
  }
  snapshots_.read(snap_);
  if (reset_server_) reset_server_->poll(now, snap_, *reset_requests_);
  if (truth_in_ && truth_in_->read(truth_)) has_truth_ = true;

  TrajectorySample s;
  s.timestamp_ns = now;
  s.odom_x_m = snap_.odom_pose.x_m;
  s.odom_y_m = snap_.odom_pose.y_m;
  s.odom_yaw_rad = snap_.odom_pose.yaw_rad;
  s.commanded_linear_mps = snap_.commanded_linear_mps;
  s.commanded_angular_radps = snap_.commanded_angular_radps;
  if (has_truth_) {
    s.has_truth = true;
    s.true_x_m = truth_.pose.x_m;
    s.true_y_m = truth_.pose.y_m;
    s.true_yaw_rad = truth_.pose.yaw_rad;
    s.true_linear_mps = truth_.linear_mps;
  }
  log_.push(s);

  if (rss_mb_sample_ < 0 && now - start_ns_ >= hal::from_seconds(opt_.rss_sample_at_s)) rss_mb_sample_ = resident_set_mb();
  if (now >= next_watchdog_ns_) {
    check_watchdog();
    next_watchdog_ns_ += hal::from_seconds(opt_.watchdog_check_s);
  }
  if (now >= next_status_ns_) {
    rss_mb_latest_ = resident_set_mb();
    if (opt_.print_status) print_status(now);
    next_status_ns_ += hal::kNsPerS;
  }
}

void HousekeepingLoop::check_watchdog() noexcept {
  bool all_alive = true;
  for (Watched& w : watched_) {
    const std::uint64_t hb = w.runner->heartbeat();
    if (hb == w.last_heartbeat) all_alive = false;
    w.last_heartbeat = hb;
  }
  if (all_alive) {
    notifier_.notify("WATCHDOG=1");
  } else {
    ++stalls_;  // no WATCHDOG=1: systemd restarts us if this persists past WatchdogSec
  }
}

void HousekeepingLoop::print_status(hal::timestamp_ns now) noexcept {
  double late_us = 0;
  for (Watched& w : watched_) {
    const double l = static_cast<double>(w.runner->take_recent_max_lateness()) * 1e-3;
    if (l > late_us) late_us = l;
  }
  char line[256];
  const int n = std::snprintf(
      line, sizeof line, "%st=%7.1fs  pose x=%6.2f y=%6.2f yaw=%6.1fdeg  v=%5.2fm/s w=%5.2frad/s  wp %u/%u  late_max=%.0fus  safety=%s%s",
      opt_.status_is_tty ? "\r" : "", hal::to_seconds(now - start_ns_), snap_.odom_pose.x_m, snap_.odom_pose.y_m,
      snap_.odom_pose.yaw_rad * 180.0 / std::numbers::pi, snap_.commanded_linear_mps, snap_.commanded_angular_radps,
      snap_.waypoint_index, snap_.waypoints_total, late_us, control::to_string(snap_.safety_state),
      opt_.status_is_tty ? "   " : "\n");
  if (n > 0) {
    const auto len = static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof line) - 1));
    if (opt_.writer) {
      opt_.writer->post(line, len);  // the watchdog path never waits for the journal
    } else {
      const ssize_t ignored = ::write(STDOUT_FILENO, line, len);
      (void)ignored;
    }
  }
}

void HousekeepingLoop::finish_status() noexcept {
  if (opt_.print_status && opt_.status_is_tty) {
    const ssize_t ignored = ::write(STDOUT_FILENO, "\n", 1);
    (void)ignored;
  }
}

}  // namespace robot::app
