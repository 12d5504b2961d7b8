#pragma once
// What a fixed-rate loop runs. The same body runs under the real-time thread and under the
// lockstep executor; it must not allocate, lock or block in step().
#include "drivers/hal/time.hpp"

namespace robot::runtime {

class LoopBody {
 public:
  virtual ~LoopBody() = default;
  // now: the deadline this cycle was scheduled for, on the loop's clock.
  virtual void step(hal::timestamp_ns now) noexcept = 0;
};

}  // namespace robot::runtime
