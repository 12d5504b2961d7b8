#include "drivers/canopen/cia402.hpp"

namespace robot::drivers::canopen {

const char* to_string(DriveState s) {
  switch (s) {
    case DriveState::NotReadyToSwitchOn: return "not_ready_to_switch_on";
    case DriveState::SwitchOnDisabled: return "switch_on_disabled";
    case DriveState::ReadyToSwitchOn: return "ready_to_switch_on";
    case DriveState::SwitchedOn: return "switched_on";
    case DriveState::OperationEnabled: return "operation_enabled";
    case DriveState::QuickStopActive: return "quick_stop_active";
    case DriveState::FaultReactionActive: return "fault_reaction_active";
    case DriveState::Fault: return "fault";
    case DriveState::Unknown: return "unknown";
  }
  return "unknown";
}

DriveState decode_statusword(std::uint16_t sw) {
  // Bits: 0 ready to switch on, 1 switched on, 2 operation enabled, 3 fault, 5 quick stop, 6 switch on disabled.
  if ((sw & 0x004F) == 0x0000) return DriveState::NotReadyToSwitchOn;
  if ((sw & 0x004F) == 0x0040) return DriveState::SwitchOnDisabled;
  if ((sw & 0x006F) == 0x0021) return DriveState::ReadyToSwitchOn;
  if ((sw & 0x006F) == 0x0023) return DriveState::SwitchedOn;
  if ((sw & 0x006F) == 0x0027) return DriveState::OperationEnabled;
  if ((sw & 0x006F) == 0x0007) return DriveState::QuickStopActive;
  if ((sw & 0x004F) == 0x000F) return DriveState::FaultReactionActive;
  if ((sw & 0x004F) == 0x0008) return DriveState::Fault;
  return DriveState::Unknown;
}

std::uint16_t PowerStateMachine::next(DriveState s, Target target) noexcept {
  namespace cw = controlword;
  if (s != DriveState::Fault) reset_high_ = false;
  if (target == Target::QuickStop) return s == DriveState::OperationEnabled || s == DriveState::QuickStopActive ? cw::kQuickStop : cw::kDisableVoltage;
  switch (s) {
    case DriveState::Fault:
      // The reset acts on a rising edge of bit 7: low one cycle, high the next.
      reset_high_ = !reset_high_;
      return reset_high_ ? cw::kFaultReset : cw::kDisableVoltage;
    case DriveState::FaultReactionActive:
    case DriveState::NotReadyToSwitchOn:
    case DriveState::Unknown:
      return cw::kDisableVoltage;  // wait: the drive moves on by itself
    case DriveState::SwitchOnDisabled:
      return target == Target::Enabled ? cw::kShutdown : cw::kDisableVoltage;
    case DriveState::ReadyToSwitchOn:
      return target == Target::Enabled ? cw::kSwitchOn : cw::kDisableVoltage;
    case DriveState::SwitchedOn:
      return target == Target::Enabled ? cw::kEnableOperation : cw::kShutdown;
    case DriveState::OperationEnabled:
      return target == Target::Enabled ? cw::kEnableOperation : cw::kShutdown;
    case DriveState::QuickStopActive:
      return cw::kDisableVoltage;  // leave quick stop through switch on disabled
  }
  return cw::kDisableVoltage;
}

}  // namespace robot::drivers::canopen
