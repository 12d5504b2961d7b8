#pragma once
#include <atomic>
#include <cstdint>
#include <mutex>

namespace robot::app {

// Blocks SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1 (and SIGUSR2, SIGALRM, SIGVTALRM, SIGXCPU, SIGIO,
// which would otherwise kill it abruptly) in the calling thread and ignores SIGPIPE.
// robotd calls it from its executable's pre-init array, before any library constructor runs, so
// that a signal during start-up waits for the signal thread instead of killing the process.
void block_signals_early() noexcept;

// Takes those signals on one thread (sigwait): all but SIGUSR1 set the returned
// flag, and the loops stop with a zero command, a complete recording and report (SIGHUP is a stop:
// robotd has no reload). SIGUSR1 is an operator reset request (`systemctl kill -s USR1 robotd`),
// counted in operator_reset_requests() as `robot reset` requests are.
const std::atomic<bool>& install_stop_signals();

// Operator reset requests so far (SIGUSR1 and the control socket); the control loop acts on changes.
std::atomic<std::uint32_t>& operator_reset_requests();

}  // namespace robot::app
