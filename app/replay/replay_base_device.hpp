#pragma once
// The base as it was recorded: read() hands out the recorded wheel readings whose time has come on
// the replay clock, exactly as the drives delivered them; commands are accepted and counted (the
// recording cannot be steered).
#include <span>
#include <vector>

#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device.hpp"

namespace robot::app {

class ReplayBaseDevice final : public hal::BaseDevice {
 public:
  ReplayBaseDevice(const std::vector<hal::WheelState>& samples, const hal::Clock& clock) : samples_(samples), clock_(clock) {}
  const char* name() const noexcept override { return "replay_base"; }
  hal::Status configure() noexcept override { state_ = hal::DeviceState::Configured; return hal::Status::Ok; }
  hal::Status activate() noexcept override {
    if (state_ == hal::DeviceState::Unconfigured) return hal::Status::NotConfigured;
    state_ = hal::DeviceState::Active;
    return hal::Status::Ok;
  }
  hal::Status deactivate() noexcept override { state_ = hal::DeviceState::Configured; return hal::Status::Ok; }
  hal::DeviceState state() const noexcept override { return state_; }
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }

  hal::Status write(const hal::BaseCommand&) noexcept override {
    counters_.increment(0);
    return state_ == hal::DeviceState::Active ? hal::Status::Ok : hal::Status::NotConfigured;
  }
  hal::Status read(hal::WheelState& out) noexcept override {
    if (state_ != hal::DeviceState::Active) return hal::Status::NotConfigured;
    const hal::timestamp_ns now = clock_.now();
    bool got = false;
    while (next_ < samples_.size() && samples_[next_].timestamp_ns <= now) {
      if (got) counters_.increment(1);  // more than one reading per cycle: the older one is skipped
      out = samples_[next_++];
      got = true;
    }
    if (got) counters_.increment(2);
    return got ? hal::Status::Ok : hal::Status::NoData;
  }
  bool finished() const { return next_ >= samples_.size(); }

 private:
  const std::vector<hal::WheelState>& samples_;
  const hal::Clock& clock_;
  std::size_t next_ = 0;
  hal::DeviceState state_ = hal::DeviceState::Unconfigured;
  hal::CounterSet<3> counters_{{"commands_ignored", "readings_skipped", "readings"}};
};

}  // namespace robot::app
