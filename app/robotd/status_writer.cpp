#include "app/robotd/status_writer.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace robot::app {

StatusWriter::StatusWriter(int fd) : fd_(fd), thread_([this] { run(); }) {}

StatusWriter::~StatusWriter() {
  stop_.store(true);
  thread_.join();
}

void StatusWriter::post(const char* text, std::size_t n) noexcept {
  Line l;
  l.n = static_cast<std::uint16_t>(std::min(n, l.text.size()));
  std::memcpy(l.text.data(), text, l.n);
  if (!queue_.try_push(l)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

void StatusWriter::run() noexcept {
  // Polled: status lines come once a second, so 20 ms of latency costs nothing and needs no lock.
  Line l;
  for (;;) {
    const bool stopping = stop_.load();
    while (queue_.try_pop(l)) {
      std::size_t off = 0;
      while (off < l.n) {
        const ssize_t w = ::write(fd_, l.text.data() + off, l.n - off);  // may block: only this thread waits
        if (w <= 0) break;
        off += static_cast<std::size_t>(w);
      }
      written_.fetch_add(1, std::memory_order_relaxed);
    }
    if (stopping) return;
    const timespec ts{0, 20'000'000};
    nanosleep(&ts, nullptr);
  }
}

}  // namespace robot::app
