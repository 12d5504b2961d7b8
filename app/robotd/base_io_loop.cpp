#include "app/robotd/base_io_loop.hpp"

namespace robot::app {

BaseIoLoop::BaseIoLoop(hal::BaseDevice& base, hal::Mailbox<hal::WheelState>& wheels_out,
                       hal::Mailbox<hal::BaseCommand>& commands_in, double command_timeout_s)
    : base_(base), wheels_out_(wheels_out), commands_in_(commands_in),
      command_timeout_ns_(hal::from_seconds(command_timeout_s)) {}

void BaseIoLoop::step(hal::timestamp_ns now) noexcept {
  hal::WheelState ws;
  switch (base_.read(ws)) {
    case hal::Status::Ok:
      ++counters_.readings;
      wheels_out_.publish(ws);
      if (feed_) feed_->try_push(ws);
      wheel_feeds_.push(ws);
      break;
    case hal::Status::NoData: ++counters_.no_data; break;
    default: ++counters_.read_errors; break;
  }

  commands_in_.read(last_cmd_);
  hal::BaseCommand out = last_cmd_;
  if (last_cmd_.sequence == 0 || now - last_cmd_.timestamp_ns > command_timeout_ns_) {
    // The control loop has gone quiet: stop the base ourselves rather than repeat an old command.
    if (last_cmd_.sequence != 0) ++counters_.stale_commands;
    out = hal::BaseCommand{};
    out.fault_reset = last_cmd_.fault_reset;  // a stop is not a reset request
    out.timestamp_ns = now;
    out.sequence = ++stop_seq_ | 0x80000000u;
  }
  if (base_.write(out) != hal::Status::Ok) ++counters_.write_errors;
}

}  // namespace robot::app
