#pragma once
// The IMU loop: runs the IMU driver's state machine when it has one (the MTi: start-up,
// streaming, recovery) and hands every sample on: latest value, the pipelines and the
// recorder (each its own queue). Polled at twice the device rate so that a sample waits at most
// half a period.
#include <cstdint>

#include "app/robotd/feed_fan_out.hpp"
#include "app/robotd/loop_messages.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/device.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/xsens/xsens_mti.hpp"

namespace robot::app {

class ImuLoop final : public runtime::LoopBody {
 public:
  ImuLoop(hal::ImuDevice& imu, drivers::xsens::XsensMti* driver, hal::Mailbox<hal::ImuSample>& out)
      : imu_(imu), driver_(driver), out_(out) {}
  // Start-up only: every sample also goes to this consumer (a pipeline); false if too many.
  bool add_feed(ImuQueue* q) { return feeds_.add(q); }
  // Start-up only.
  void set_recording_feed(ImuQueue* q) { record_ = q; }
  void step(hal::timestamp_ns) noexcept override {
    if (driver_) driver_->poll();
    hal::ImuSample s;
    while (imu_.read(s) == hal::Status::Ok) {
      out_.publish(s);
      feeds_.push(s);
      if (record_) record_->try_push(s);
      ++samples_;
    }
  }
  std::uint64_t samples() const { return samples_; }

 private:
  hal::ImuDevice& imu_;
  drivers::xsens::XsensMti* driver_;
  hal::Mailbox<hal::ImuSample>& out_;
  FeedFanOut<ImuQueue> feeds_;
  ImuQueue* record_ = nullptr;
  std::uint64_t samples_ = 0;
};

}  // namespace robot::app
