#pragma once
// The base I/O loop body: reads the drives' feedback and writes the latest command, every cycle
// (the drives expect a steady stream; a command older than the timeout is replaced by a stop).
#include <cstdint>

#include "app/robotd/feed_fan_out.hpp"
#include "app/robotd/loop_messages.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/base_command.hpp"
#include "drivers/hal/device.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::app {

struct BaseIoCounters {
  std::uint64_t readings = 0;
  std::uint64_t no_data = 0;
  std::uint64_t read_errors = 0;
  std::uint64_t write_errors = 0;
  std::uint64_t stale_commands = 0;
};

class BaseIoLoop final : public runtime::LoopBody {
 public:
  BaseIoLoop(hal::BaseDevice& base, hal::Mailbox<hal::WheelState>& wheels_out,
             hal::Mailbox<hal::BaseCommand>& commands_in, double command_timeout_s);
  void step(hal::timestamp_ns now) noexcept override;
  const BaseIoCounters& counters() const { return counters_; }
  // Also queue every reading here (for the recorder); start-up only.
  void set_recording_feed(hal::SpscQueue<hal::WheelState, 512>* q) { feed_ = q; }
  // Start-up only: every wheel reading also goes to this consumer (a pipeline); false if too many.
  bool add_wheel_feed(WheelFeedQueue* q) { return wheel_feeds_.add(q); }

 private:
  hal::BaseDevice& base_;
  hal::Mailbox<hal::WheelState>& wheels_out_;
  hal::Mailbox<hal::BaseCommand>& commands_in_;
  hal::duration_ns command_timeout_ns_;
  hal::BaseCommand last_cmd_{};
  std::uint32_t stop_seq_ = 0;
  BaseIoCounters counters_;
  hal::SpscQueue<hal::WheelState, 512>* feed_ = nullptr;
  FeedFanOut<WheelFeedQueue> wheel_feeds_;
};

}  // namespace robot::app
