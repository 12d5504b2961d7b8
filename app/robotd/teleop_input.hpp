#pragma once
// Teleoperation from the network (a Foxglove client's or a ROS 2 node's cmd_vel): it claims the
// steering like a pipeline that drives, so a command is shaped by the unicycle controller's limits,
// passes the safety supervisor, and a source that falls silent for steering.timeout_s stops the
// robot. Off unless the robot file asks; it cannot share the steering with a pipeline that steers.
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
  // Start-up: empty, or the pipeline that already steers.
  std::string claim(SteeringClaim& steering, const hal::Clock& clock) {
    if (steering.claimed()) return steering.owner();
    box_ = steering.claim("teleop");
    clock_ = &clock;
    return {};
  }

  void command(double linear_mps, double angular_radps) noexcept override {
    if (!box_) return;
    received_.fetch_add(1, std::memory_order_relaxed);
    SteeringCommand c;
    c.linear_mps = linear_mps;
    c.angular_radps = angular_radps;
    c.hold = false;
    // Two servers may both deliver commands: the mailbox has one writer at a time. Never the
    // real-time side: the control loop only reads.
    std::lock_guard<std::mutex> lock(write_mutex_);
    c.timestamp_ns = clock_->now();
    box_->publish(c);
  }
  std::uint64_t received() const { return received_.load(std::memory_order_relaxed); }

 private:
  hal::Mailbox<SteeringCommand>* box_ = nullptr;
  const hal::Clock* clock_ = nullptr;
  std::mutex write_mutex_;
  std::atomic<std::uint64_t> received_{0};
};

}  // namespace robot::app
