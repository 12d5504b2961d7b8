#include "app/robotd/stop_signals.hpp"

#include <csignal>

namespace robot::app {

namespace {
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<std::uint32_t> g_resets{0};
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
extern "C" void on_stop_signal(int) { g_stop.store(true); }
extern "C" void on_reset_signal(int) { g_resets.fetch_add(1); }
}  // namespace

std::atomic<std::uint32_t>& operator_reset_requests() { return g_resets; }

const std::atomic<bool>& install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  struct sigaction reset {};
  reset.sa_handler = on_reset_signal;
  sigemptyset(&reset.sa_mask);
  reset.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &reset, nullptr);
  return g_stop;
}

}  // namespace robot::app
