// The drive twin's CiA 402 power state machine (every transition of the standard's diagram, the
// fault reaction included), its statusword, and the motor: it follows the target only when
// operation is enabled and in the mode selected (profile velocity ramped by 0x6083, cyclic
// synchronous velocity as commanded); otherwise it brakes to a stop.
#include <algorithm>
#include <cmath>

#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::sim {

namespace {
using drive_twin::Power;
constexpr std::int8_t kProfileVelocity = 3, kCyclicSyncVelocity = 9;
// Commands of the controlword (bits 0-3 and 7), CiA 402 table "device control commands".
bool shutdown(std::uint16_t cw) { return (cw & 0x87) == 0x06; }
bool switch_on(std::uint16_t cw) { return (cw & 0x8F) == 0x07; }  // also "disable operation"
bool enable_operation(std::uint16_t cw) { return (cw & 0x8F) == 0x0F; }
bool disable_voltage(std::uint16_t cw) { return (cw & 0x82) == 0x00; }
bool quick_stop(std::uint16_t cw) { return (cw & 0x86) == 0x02; }
}  // namespace

void Cia402DriveTwin::on_controlword(Node& n, std::uint16_t cw) {
  const std::uint16_t prev = n.controlword;
  n.controlword = cw;
  switch (n.power) {
    case Power::NotReadyToSwitchOn:
    case Power::FaultReactionActive:
      return;  // the drive moves on by itself
    case Power::Fault:
      // 15: fault reset on the rising edge of bit 7, refused while the cause persists; the
      // drive reports the error gone (EMCY 0x0000) as CiA 301 asks.
      if ((cw & 0x80) && !(prev & 0x80) && !n.fault_held) {
        n.power = Power::SwitchOnDisabled;
        n.error_code = 0;
        n.error_register = 0;
        emcy(n, 0x0000, 0x00);
      }
      return;
    case Power::SwitchOnDisabled:
      if (shutdown(cw)) n.power = Power::ReadyToSwitchOn;  // 2
      return;
    case Power::ReadyToSwitchOn:
      if (disable_voltage(cw) || quick_stop(cw)) n.power = Power::SwitchOnDisabled;  // 7
      else if (switch_on(cw)) n.power = Power::SwitchedOn;                       // 3
      else if (enable_operation(cw)) n.power = Power::OperationEnabled;          // 3 + 4
      return;
    case Power::SwitchedOn:
      if (disable_voltage(cw) || quick_stop(cw)) n.power = Power::SwitchOnDisabled;  // 10
      else if (shutdown(cw)) n.power = Power::ReadyToSwitchOn;                   // 6
      else if (enable_operation(cw)) n.power = Power::OperationEnabled;          // 4
      return;
    case Power::OperationEnabled:
      if (disable_voltage(cw)) n.power = Power::SwitchOnDisabled;  // 9
      else if (quick_stop(cw)) n.power = n.quick_stop_option == 0 ? Power::SwitchOnDisabled : Power::QuickStopActive;  // 11
      else if (shutdown(cw)) n.power = Power::ReadyToSwitchOn;      // 8
      else if (switch_on(cw)) n.power = Power::SwitchedOn;          // 5
      return;
    case Power::QuickStopActive:
      if (disable_voltage(cw)) n.power = Power::SwitchOnDisabled;  // 12
      else if (enable_operation(cw) && n.quick_stop_option >= 5) n.power = Power::OperationEnabled;  // 16
      return;
  }
}

void Cia402DriveTwin::fault(Node& n, std::uint16_t code) {
  // 13: any state to fault reaction active; the drive brakes on its quick-stop ramp, then (14)
  // enters Fault by itself.
  n.error_code = code;
  n.error_register |= 0x01;
  emcy(n, code, n.error_register);
  if (n.power != Power::Fault) n.power = Power::FaultReactionActive;
}

std::uint16_t Cia402DriveTwin::statusword_of(const Node& n) const {
  // Bit 4 "voltage enabled" is set while the power stage is on; bit 5 "quick stop" is low while
  // a quick stop is active; bit 9 remote; bit 10 target reached.
  std::uint16_t sw = 0x0200;
  switch (n.power) {
    case Power::NotReadyToSwitchOn: break;
    case Power::SwitchOnDisabled: sw |= 0x0040; break;
    case Power::ReadyToSwitchOn: sw |= 0x0021; break;
    case Power::SwitchedOn: sw |= 0x0023; break;
    case Power::OperationEnabled: sw |= 0x0037; break;
    case Power::QuickStopActive: sw |= 0x0017; break;
    case Power::FaultReactionActive: sw |= 0x001F; break;
    case Power::Fault: sw |= 0x0008; break;
  }
  if (n.power == Power::OperationEnabled && n.velocity == n.target_velocity) sw |= 0x0400;
  return sw;
}

void Cia402DriveTwin::move_motor(Node& n, double dt, hal::timestamp_ns now) {
  if (n.power == Power::NotReadyToSwitchOn) n.power = Power::SwitchOnDisabled;  // 1: initialised
  if (n.mode_switch_at >= 0 && now >= n.mode_switch_at) {
    n.mode_display = n.mode;
    n.mode_switch_at = -1;
  }
  // Enabled, in a velocity mode: towards the target. Anything else: down to standstill, on the
  // slow-down ramp for quick-stop options 1 and 5, else on the quick-stop ramp (a drive with its
  // power stage off brakes too; this twin does not coast).
  const bool moving = n.power == Power::OperationEnabled && (n.mode_display == kProfileVelocity || n.mode_display == kCyclicSyncVelocity);
  const double target = moving ? n.target_velocity : 0.0;
  double rate = n.quick_stop_decel;
  if (moving) rate = n.mode_display == kCyclicSyncVelocity ? 0.0 : n.profile_accel;
  if (n.power == Power::QuickStopActive && (n.quick_stop_option == 1 || n.quick_stop_option == 5)) rate = n.profile_accel;
  if (rate <= 0 || dt <= 0) {
    n.speed = target;
  } else {
    const double step = rate * dt;
    n.speed = std::clamp(target, n.speed - step, n.speed + step);
  }
  if (n.speed == 0.0) {
    if (n.power == Power::FaultReactionActive) n.power = Power::Fault;  // 14
    if (n.power == Power::QuickStopActive && n.quick_stop_option <= 4) n.power = Power::SwitchOnDisabled;  // 12
  }
  if (n.external) return;  // the simulated base reports position and velocity (set_actual)
  n.velocity = static_cast<std::int32_t>(std::lround(n.speed));
  n.position += n.speed * dt;
}

}  // namespace robot::sim
