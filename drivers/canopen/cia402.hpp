#pragma once
// CiA 402 (drives and motion control) power state machine, as seen from the master: the state a
// drive reports in its statusword (0x6041) and the controlword (0x6040) that moves it towards
// "operation enabled", including a fault reset on a rising edge of bit 7.
#include <cstdint>

namespace robot::drivers::canopen {

enum class DriveState : std::uint8_t {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,
};

const char* to_string(DriveState s);

// Decodes the state bits of a statusword (the standard's table of masks).
DriveState decode_statusword(std::uint16_t statusword);

namespace controlword {
constexpr std::uint16_t kShutdown = 0x0006;          // -> ready to switch on
constexpr std::uint16_t kSwitchOn = 0x0007;          // -> switched on
constexpr std::uint16_t kEnableOperation = 0x000F;   // -> operation enabled
constexpr std::uint16_t kDisableVoltage = 0x0000;    // -> switch on disabled
constexpr std::uint16_t kQuickStop = 0x0002;         // -> quick stop active
constexpr std::uint16_t kFaultReset = 0x0080;        // rising edge of bit 7
}  // namespace controlword

// Next controlword to reach (or hold) `target` from `state`. Fault reset needs a rising edge, so
// in Fault it alternates 0x0000 / 0x0080 across calls.
class PowerStateMachine {
 public:
  enum class Target : std::uint8_t { Enabled, Disabled, QuickStop };
  std::uint16_t next(DriveState state, Target target) noexcept;

 private:
  bool reset_high_ = false;
};

}  // namespace robot::drivers::canopen
