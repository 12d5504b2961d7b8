#include "app/runtime/thread_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace robot::runtime {

namespace {
SetupResult failure(const char* what, int err) {
  SetupResult r;
  r.ok = false;
  std::snprintf(r.message, sizeof r.message, "%s: %s", what, std::strerror(err));
  return r;
}
}  // namespace

SetupResult lock_process_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    return failure("mlockall failed (raise LimitMEMLOCK or grant CAP_IPC_LOCK)", errno);
  return {};
}

void prefault_stack(std::size_t bytes) {
  // Each page is written so the kernel maps it now, not inside the first late cycle.
  auto* stack = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) stack[i] = 0;
}

SetupResult set_realtime_priority(int priority) {
  if (priority <= 0) return {};
  sched_param sp{};
  sp.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (err != 0) return failure("SCHED_FIFO refused, running with normal scheduling (grant CAP_SYS_NICE / LimitRTPRIO)", err);
  return {};
}

SetupResult set_cpu_affinity(int cpu) {
  if (cpu < 0) return {};
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  if (err != 0) return failure("CPU affinity refused", err);
  return {};
}

}  // namespace robot::runtime
