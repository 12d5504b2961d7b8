#pragma once
// The non-real-time loop: records the run, prints the live status line once a second, samples
// memory, and feeds the systemd watchdog only while every watched loop's heartbeat advances.
#include <cstdint>
#include <vector>

#include "app/robotd/loop_messages.hpp"
#include "app/robotd/operator_reset_server.hpp"
#include "app/robotd/status_writer.hpp"
#include "app/robotd/sd_notify.hpp"
#include "app/robotd/trajectory_log.hpp"
#include "app/runtime/loop_body.hpp"
#include "app/runtime/loop_runner.hpp"
#include "drivers/hal/mailbox.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::app {

struct HousekeepingOptions {
  bool print_status = true;
  bool status_is_tty = false;          // overwrite one line with \r instead of printing lines
  double watchdog_check_s = 0.5;
  double rss_sample_at_s = 10.0;
  StatusWriter* writer = nullptr;      // real time: lines go through its thread; lockstep: written here
};

class HousekeepingLoop final : public runtime::LoopBody {
 public:
  HousekeepingLoop(const HousekeepingOptions& opt, hal::Mailbox<ControlSnapshot>& snapshots,
                   hal::Mailbox<sim::GroundTruth>* truth, TrajectoryLog& log, SdNotifier& notifier);
  void watch(runtime::LoopRunner& r) { watched_.push_back({&r, 0}); }  // start-up only
  // Serve `robot reset` on this socket, counting requests into `requests` (start-up only).
  void serve_resets(OperatorResetServer* server, std::atomic<std::uint32_t>* requests) {
    reset_server_ = server;
    reset_requests_ = requests;
  }
  void step(hal::timestamp_ns now) noexcept override;
  // Prints the final status line (and a newline on a TTY).
  void finish_status() noexcept;

  const ControlSnapshot& snapshot() const { return snap_; }
  const sim::GroundTruth& truth() const { return truth_; }
  bool has_truth() const { return has_truth_; }
  double rss_mb_sampled() const { return rss_mb_sample_; }  // < 0 if the run ended before the sample time
  double rss_mb_latest() const { return rss_mb_latest_; }   // sampled once a second while running
  std::uint64_t watchdog_stalls() const { return stalls_; }

 private:
  void print_status(hal::timestamp_ns now) noexcept;
  void check_watchdog() noexcept;

  struct Watched {
    runtime::LoopRunner* runner;
    std::uint64_t last_heartbeat;
  };
  HousekeepingOptions opt_;
  hal::Mailbox<ControlSnapshot>& snapshots_;
  hal::Mailbox<sim::GroundTruth>* truth_in_;
  TrajectoryLog& log_;
  SdNotifier& notifier_;
  std::vector<Watched> watched_;
  ControlSnapshot snap_{};
  sim::GroundTruth truth_{};
  bool has_truth_ = false;
  hal::timestamp_ns start_ns_ = -1;
  hal::timestamp_ns next_status_ns_ = 0;
  hal::timestamp_ns next_watchdog_ns_ = 0;
  double rss_mb_sample_ = -1.0;
  double rss_mb_latest_ = -1.0;
  std::uint64_t stalls_ = 0;
  OperatorResetServer* reset_server_ = nullptr;
  std::atomic<std::uint32_t>* reset_requests_ = nullptr;
};

}  // namespace robot::app
