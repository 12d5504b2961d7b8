#pragma once
#include <atomic>
#include <cstdint>

namespace robot::app {

// SIGINT and SIGTERM set the returned flag (async-signal-safe); the loops see it and stop.
// SIGUSR1 is an operator reset request (`systemctl kill -s USR1 robotd`), counted in
// operator_reset_requests() as `robot reset` requests are.
const std::atomic<bool>& install_stop_signals();

// Operator reset requests so far (SIGUSR1 and the control socket); the control loop acts on changes.
std::atomic<std::uint32_t>& operator_reset_requests();

}  // namespace robot::app
