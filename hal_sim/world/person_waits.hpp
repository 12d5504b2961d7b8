#pragma once
// When each simulated person stood waiting for the robot, as intervals of scenario time. A person
// who yields is the scripted walk delayed by the time spent waiting, so every reader (renderers on
// their threads, the collision monitor, the recorder, the reports after the run) asks the same
// question -- where is person i at time t -- and gets the same answer. Written by one thread (the
// physics loop, through PedestrianYielding) while others read: the intervals are append-only
// atomics with a fixed capacity allocated at construction (no allocation on the physics thread).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

namespace robot::sim {

class PersonWaits {
 public:
  static constexpr std::size_t kCapacity = 64;  // waits per person; more are refused (counted)
  static constexpr double kOpen = std::numeric_limits<double>::infinity();

  explicit PersonWaits(std::size_t people);
  // Seconds person i has spent waiting before scenario time t (0 for a person who never waited).
  double waited_s(std::size_t i, double t_s) const noexcept;
  // Whether person i is waiting at time t (a wait that has begun and not ended: "until further notice").
  bool waiting(std::size_t i, double t_s) const noexcept;
  // Writer only, in time order: begin a wait at t (false when the person's log is full), end it at t.
  bool begin(std::size_t i, double t_s) noexcept;
  void end(std::size_t i, double t_s) noexcept;
  std::size_t count(std::size_t i) const noexcept;
  std::uint64_t refused() const noexcept { return refused_.load(std::memory_order_relaxed); }

 private:
  struct Interval {
    std::atomic<double> from_s{0}, to_s{kOpen};
  };
  struct Log {
    Interval waits[kCapacity];
    std::atomic<std::size_t> n{0};
  };
  std::size_t people_;
  std::unique_ptr<Log[]> logs_;
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace robot::sim
