#pragma once
// The device lifecycle (configure -> activate -> deactivate), written once for every driver and
// simulated twin. A device implements configure() (allocating what it needs, then returning
// configured()) and its read/write; it may add work to activation and deactivation through the
// on_activate()/on_deactivate() hooks. State transitions and their refusals are the same for all.
#include "drivers/hal/device.hpp"

namespace robot::hal {

template <typename Interface>
class DeviceBase : public Interface {
 public:
  Status activate() noexcept final {
    if (state_ == DeviceState::Unconfigured) return Status::NotConfigured;
    state_ = DeviceState::Active;
    on_activate();
    return Status::Ok;
  }
  Status deactivate() noexcept final {
    if (state_ == DeviceState::Unconfigured) return Status::NotConfigured;
    on_deactivate();
    state_ = DeviceState::Configured;
    return Status::Ok;
  }
  DeviceState state() const noexcept final { return state_; }

 protected:
  Status configured() noexcept {
    state_ = DeviceState::Configured;
    return Status::Ok;
  }
  bool active() const noexcept { return state_ == DeviceState::Active; }
  virtual void on_activate() noexcept {}
  virtual void on_deactivate() noexcept {}

 private:
  DeviceState state_ = DeviceState::Unconfigured;
};

}  // namespace robot::hal
