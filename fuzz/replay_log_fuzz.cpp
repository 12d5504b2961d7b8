// libFuzzer target: arbitrary bytes as the recording `robot replay` / `robotd --replay` load
// (app/replay/replay_log.*): MCAP, the wheel, IMU and ground-truth decoding, the time checks.
#include <cstddef>
#include <cstdint>

#include "app/replay/replay_log.hpp"
#include "fuzz/fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  robot::app::ReplayLog log;
  if (robot::app::load_replay_log(robot::fuzz::input_as_file(data, size), log).empty()) {
    // What replay relies on: readings in time order, a span within the proportion rule.
    for (std::size_t i = 1; i < log.wheels.size(); ++i)
      if (log.wheels[i].timestamp_ns < log.wheels[i - 1].timestamp_ns) __builtin_trap();
    if (log.first_ns > log.last_ns) __builtin_trap();
  }
  return 0;
}
