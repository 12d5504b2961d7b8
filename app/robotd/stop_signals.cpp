#include "app/robotd/stop_signals.hpp"

#include <pthread.h>
#include <signal.h>

#include <thread>

namespace robot::app {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<std::uint32_t> g_resets{0};
static_assert(std::atomic<bool>::is_always_lock_free);
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

sigset_t taken_signals() {
  sigset_t s;
  sigemptyset(&s);
  // Every signal that would otherwise end the process without a zero command (SIGUSR1 aside).
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGXCPU, SIGIO}) sigaddset(&s, sig);
  return s;
}
}  // namespace

void block_signals_early() noexcept {
  const sigset_t s = taken_signals();
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
  // A closed stdout/stderr (a pipe whose reader went away) is an EPIPE on write, not a death.
  signal(SIGPIPE, SIG_IGN);
}

std::atomic<std::uint32_t>& operator_reset_requests() { return g_resets; }

const std::atomic<bool>& install_stop_signals() {
  block_signals_early();  // idempotent; every thread started from here on inherits the mask
  static std::once_flag once;
  std::call_once(once, [] {
    // One thread takes every signal, synchronously: no async-signal-safety questions, and a
    // signal at any instant (during start-up too) ends in the normal stop path.
    std::thread([] {
      const sigset_t s = taken_signals();
      for (;;) {
        int sig = 0;
        if (sigwait(&s, &sig) != 0) continue;
        if (sig == SIGUSR1) {
          g_resets.fetch_add(1);
        } else {
          g_stop.store(true);
        }
      }
    }).detach();
  });
  return g_stop;
}

}  // namespace robot::app
