#pragma once
// The lifecycle every simulated device shares (configure -> activate -> deactivate), written once.
// A device implements configure() (allocating what it needs, then calling configured()) and its
// read/write; activate/deactivate/state behave the same for all of them.
#include "drivers/hal/device.hpp"

namespace robot::sim {

template <typename Interface>
class SimDevice : public Interface {
 public:
  hal::Status activate() noexcept override {
    if (state_ == hal::DeviceState::Unconfigured) return hal::Status::NotConfigured;
    state_ = hal::DeviceState::Active;
    return hal::Status::Ok;
  }
  hal::Status deactivate() noexcept override {
    if (state_ == hal::DeviceState::Unconfigured) return hal::Status::NotConfigured;
    on_deactivate();
    state_ = hal::DeviceState::Configured;
    return hal::Status::Ok;
  }
  hal::DeviceState state() const noexcept override { return state_; }

 protected:
  hal::Status configured() noexcept {
    state_ = hal::DeviceState::Configured;
    return hal::Status::Ok;
  }
  bool active() const noexcept { return state_ == hal::DeviceState::Active; }
  virtual void on_deactivate() noexcept {}

 private:
  hal::DeviceState state_ = hal::DeviceState::Unconfigured;
};

}  // namespace robot::sim
