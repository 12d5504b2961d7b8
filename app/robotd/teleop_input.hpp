#pragma once
// Teleoperation from the network (a Foxglove client's or a ROS 2 node's cmd_vel): it claims the
// steering like a pipeline that drives, so a command is shaped by the unicycle controller's limits,
// passes the safety supervisor, and a source that falls silent for steering.timeout_s stops the
// robot. Off unless the robot file asks; it cannot share the steering with a pipeline that steers,
// and of several operators the first steers until silent for the steering timeout.
#include <atomic>
#include <cmath>
#include <mutex>
#include <string>

#include "app/bridge/live_server.hpp"
#include "app/robotd/steering.hpp"
#include "drivers/hal/clock.hpp"

namespace robot::app {

class TeleopInput final : public bridge::TeleopSink {
 public:
  // Start-up: empty, or the pipeline that already steers. silence_ns: how long the operator who
  // steers must be silent before another may take over (the steering timeout).
  std::string claim(SteeringClaim& steering, const hal::Clock& clock, hal::duration_ns silence_ns) {
    if (steering.claimed()) return steering.owner();
    box_ = steering.claim("teleop");
    clock_ = &clock;
    silence_ns_ = silence_ns;
    return {};
  }

  bool command(double linear_mps, double angular_radps, std::uint64_t source) noexcept override {
    if (!box_) return false;
    // Two servers (or two clients) may deliver commands: the mailbox has one writer at a time,
    // and one operator steers. Never the real-time side: the control loop only reads.
    std::lock_guard<std::mutex> lock(write_mutex_);
    const hal::timestamp_ns now = clock_->now();
    if (have_owner_ && source != owner_ && now - owner_last_ns_ <= silence_ns_) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    if (!have_owner_ || source != owner_) handovers_.fetch_add(1, std::memory_order_relaxed);
    have_owner_ = true;
    owner_ = source;
    owner_last_ns_ = now;
    received_.fetch_add(1, std::memory_order_relaxed);
    SteeringCommand c;
    c.timestamp_ns = now;
    c.linear_mps = linear_mps;
    c.angular_radps = angular_radps;
    c.hold = false;
    box_->publish(c);
    return true;
  }
  std::uint64_t received() const { return received_.load(std::memory_order_relaxed); }
  std::uint64_t refused() const { return refused_.load(std::memory_order_relaxed); }  // another operator steered
  std::uint64_t operators() const { return handovers_.load(std::memory_order_relaxed); }  // times the steering changed hands

 private:
  hal::Mailbox<SteeringCommand>* box_ = nullptr;
  const hal::Clock* clock_ = nullptr;
  hal::duration_ns silence_ns_ = 0;
  std::mutex write_mutex_;
  bool have_owner_ = false;
  std::uint64_t owner_ = 0;
  hal::timestamp_ns owner_last_ns_ = 0;
  std::atomic<std::uint64_t> received_{0}, refused_{0}, handovers_{0};
};

}  // namespace robot::app
