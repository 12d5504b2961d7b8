#pragma once
// The IMU loop: runs the IMU driver's state machine (start-up, streaming, recovery) and hands
// every sample on. Polled at twice the device rate so that a sample waits at most half a period.
#include <cstdint>

#include "app/runtime/loop_body.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/xsens/xsens_mti.hpp"

namespace robot::app {

class ImuLoop final : public runtime::LoopBody {
 public:
  ImuLoop(drivers::xsens::XsensMti& imu, hal::Mailbox<hal::ImuSample>& out) : imu_(imu), out_(out) {}
  void step(hal::timestamp_ns) noexcept override {
    imu_.poll();
    hal::ImuSample s;
    while (imu_.read(s) == hal::Status::Ok) {
      out_.publish(s);
      ++samples_;
    }
  }
  std::uint64_t samples() const { return samples_; }

 private:
  drivers::xsens::XsensMti& imu_;
  hal::Mailbox<hal::ImuSample>& out_;
  std::uint64_t samples_ = 0;
};

}  // namespace robot::app
