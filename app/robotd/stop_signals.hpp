#pragma once
#include <atomic>

namespace robot::app {

// SIGINT and SIGTERM set the returned flag (async-signal-safe); the loops see it and stop.
const std::atomic<bool>& install_stop_signals();

}  // namespace robot::app
