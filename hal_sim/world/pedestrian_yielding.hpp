#pragma once
// People who see the robot in their way wait for it, as pedestrians do: a walking person who has
// the robot ahead of them, whose next look_ahead_s of path would bring them within their personal
// space of it (the robot going on as it moves now), who is a stride from that, and for whom
// standing still keeps more room, stops; they walk on once the way is clear. Only the person's own
// walk changes, so the robot's faults stay counted: a person standing still, a robot catching up a
// person from behind, a robot driving at a waiting person -- all still contacts. Runs on the
// physics thread before the collision monitor, deterministic on the simulated clock,
// allocation-free after construction.
#include <cstdint>

#include "hal_sim/sensors/sim_context.hpp"
#include "hal_sim/sim_world.hpp"
#include "hal_sim/world/actors.hpp"

namespace robot::sim {

struct YieldParams {
  double footprint_radius_m = 0.3;  // the robot as people see it (the collision monitor's footprint)
  double person_radius_m = 0.22;    // the collision monitor's person
  double look_ahead_s = 2.0;        // how far ahead a walker judges the robot's and their own motion
  double sample_s = 0.1;            // steps of that judgement
  double stride_s = 0.5;            // a walker stops when this much more walking would put them in the way
  double resume_margin_m = 0.1;     // a waiting person walks on only with this much more room (no stutter)
  double standing_gain_m = 0.1;     // standing must keep this much more room than walking to be worth it
  double check_rate_hz = 50;
};

struct YieldStats {
  std::uint64_t waits = 0;  // waits begun, every person
  double wait_s = 0;        // time spent waiting, summed over people
  std::uint64_t checks = 0;
};

class PedestrianYielding final : public SimSensor {
 public:
  PedestrianYielding(Actors& actors, const SimContext& ctx, const YieldParams& p);
  void sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept override;
  const YieldStats& stats() const { return stats_; }
  std::uint64_t refused() const { return actors_.waits().refused(); }

 private:
  // Whether person i (not waiting: walking on from script_s) would wait for the robot at `truth`.
  bool should_wait(std::size_t i, double script_s, bool waiting, const GroundTruth& truth) const;

  Actors& actors_;
  const SimContext& ctx_;
  YieldParams p_;
  hal::duration_ns period_ns_;
  hal::timestamp_ns next_ns_ = 0, last_ns_ = -1;
  YieldStats stats_;
};

}  // namespace robot::sim
