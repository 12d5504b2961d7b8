#pragma once
// systemd service notifications (READY=1, WATCHDOG=1, STOPPING=1, STATUS=...). A no-op when robotd
// was not started by systemd (no NOTIFY_SOCKET). Speaks the documented datagram protocol itself
// rather than linking libsystemd: that library and its six dependencies made robotd's start-up
// (the window before it can take signals) several milliseconds longer.
#include <cstdint>

namespace robot::app {

class SdNotifier {
 public:
  SdNotifier();
  bool enabled() const { return enabled_; }
  // Watchdog interval requested by the unit (WATCHDOG_USEC), 0 if none.
  std::uint64_t watchdog_usec() const { return watchdog_usec_; }
  bool notify(const char* state) noexcept;
  std::uint64_t sent() const { return sent_; }

 private:
  bool enabled_ = false;
  std::uint64_t watchdog_usec_ = 0;
  std::uint64_t sent_ = 0;
};

}  // namespace robot::app
