#include "app/robot/cpu_load.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cstdint>

namespace robot::app {

int CpuLoad::start() {
  stop();
  stop_.store(false);
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  for (long cpu = 0; cpu < (cpus > 0 ? cpus : 1); ++cpu) {
    threads_.emplace_back([this, cpu] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<int>(cpu), &set);
      pthread_setaffinity_np(pthread_self(), sizeof set, &set);  // best effort: unpinned still loads a core
      pthread_setname_np(pthread_self(), "rt-check:load");
      // Arithmetic the compiler cannot drop, and a relaxed load of the flag: the core never idles.
      volatile std::uint64_t x = 1;
      while (!stop_.load(std::memory_order_relaxed)) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    });
  }
  return threads();
}

void CpuLoad::stop() {
  stop_.store(true);
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

}  // namespace robot::app
