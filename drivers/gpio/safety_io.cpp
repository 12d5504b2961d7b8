#include "drivers/gpio/safety_io.hpp"

namespace robot::drivers::gpio {

hal::Status SafetyIo::configure() noexcept {
  hal::Status s = lines_.request_input(p_.estop_line.c_str(), estop_);
  if (s == hal::Status::Ok && !p_.enable_line.empty()) s = lines_.request_input(p_.enable_line.c_str(), enable_);
  if (s == hal::Status::Ok && !p_.reset_line.empty()) s = lines_.request_input(p_.reset_line.c_str(), reset_);
  if (s == hal::Status::Ok) s = lines_.request_output(p_.motor_enable_line.c_str(), false, motor_);  // motors off
  if (s == hal::Status::Ok && !p_.led_line.empty()) s = lines_.request_output(p_.led_line.c_str(), false, led_);
  if (s != hal::Status::Ok) {
    lines_.release_all();
    return s;
  }
  // The level right after the request: an e-stop already pressed at start-up is pressed.
  bool level = p_.estop_pressed_level;
  if (lines_.get(estop_, level) != hal::Status::Ok) counters_.increment(2);
  raw_pressed_ = pressed_ = (level == p_.estop_pressed_level);
  released_since_ = clock_.now();
  return configured();
}

void SafetyIo::on_deactivate() noexcept {
  if (motor_ >= 0) lines_.set(motor_, false);
  motor_on_ = false;
}

hal::Status SafetyIo::read(hal::DigitalInputs& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  LineEvent ev;
  hal::Status s;
  while ((s = lines_.next_event(estop_, ev)) == hal::Status::Ok) {
    const bool pressed_now = ev.rising == p_.estop_pressed_level;
    if (pressed_now && !raw_pressed_) {
      if (!pressed_) counters_.increment(0);
      pressed_ = true;  // a press stops at once
    } else if (!pressed_now && raw_pressed_) {
      released_since_ = now;
    }
    if (pressed_now != raw_pressed_ && pressed_ && !pressed_now) counters_.increment(1);
    raw_pressed_ = pressed_now;
  }
  if (s != hal::Status::NoData) {
    counters_.increment(2);
    pressed_ = true;  // a line we cannot read is a pressed e-stop
  }
  if (pressed_ && !raw_pressed_ && now - released_since_ >= hal::from_seconds(p_.debounce_ms * 1e-3)) pressed_ = false;
  out.timestamp_ns = now;
  out.sequence = ++seq_;
  out.device_id = p_.device_id;
  out.estop_pressed = pressed_;
  bool en = true;
  if (enable_ >= 0 && lines_.get(enable_, en) != hal::Status::Ok) en = false;
  out.enable_switch = en;
  bool reset = false;
  if (reset_ >= 0 && lines_.get(reset_, reset) != hal::Status::Ok) reset = false;  // unreadable: no request
  out.reset_button = reset;
  return hal::Status::Ok;
}

hal::Status SafetyIo::set_motor_enable(bool on) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const bool want = on && !pressed_;  // never enable the motors while the e-stop is pressed
  const hal::Status s = lines_.set(motor_, want);
  if (s == hal::Status::Ok) motor_on_ = want;
  return s;
}

hal::Status SafetyIo::set_led(bool on) noexcept {
  if (led_ < 0) return hal::Status::Unavailable;
  return lines_.set(led_, on);
}

}  // namespace robot::drivers::gpio
