#pragma once
// The obstacle stop: from the nearest obstacle an estimator sees in the driving corridor, the
// highest forward speed from which the robot can still brake to a halt stop_distance_m short of it
// (v = sqrt(2 a (d - stop))), so it slows on the approach and stops before the obstacle instead of
// braking at the last moment. An obstacle report that is missing, stale or unhealthy caps the
// robot at a creeping speed: not seeing is not the same as seeing nothing; blind for long, it stops.
// Turning and reversing are not limited (the corridor is ahead).
#include <cstdint>
#include <limits>

#include "drivers/hal/time.hpp"

namespace robot::control {

struct ObstacleAhead {
  hal::timestamp_ns timestamp_ns = 0;  // the frame the report came from
  bool healthy = false;                // the estimator trusts its map
  bool found = false;                  // an obstacle lies in the corridor ahead
  double clearance_m = 0;              // from the front of the footprint to the obstacle
};

struct ObstacleStopParams {
  bool enabled = false;          // on when an estimator feeds the guard
  double stop_distance_m = 0.8;  // the gap kept in front of the footprint (the map errs by up to 0.3 m at 1 m)
  double decel_mps2 = 0.5;       // the braking used for the approach profile
  double timeout_s = 1.0;        // an older report counts as none
  double blind_speed_mps = 0.15;  // the cap without a fresh, healthy report
  // Blind for longer than this (a featureless or dark scene, a camera that died) and the robot
  // stops until the estimator sees again: creeping on unseen for ever ends in what it cannot see.
  double blind_stop_after_s = 3.0;
};

struct ObstacleGuardState {
  double speed_cap_mps = std::numeric_limits<double>::infinity();
  bool blind = false;     // no fresh healthy report
  bool stopping = false;  // the cap is (almost) zero: an obstacle within the stop distance
  bool blind_stop = false;  // ... or blind for longer than blind_stop_after_s
};

class ObstacleGuard {
 public:
  void configure(const ObstacleStopParams& p) {
    p_ = p;
    last_ = {};
    blind_since_ns_ = -1;
  }
  void on_report(const ObstacleAhead& r) { last_ = r; }
  // Called once per control step, in time order (it keeps the time blindness began).
  ObstacleGuardState evaluate(hal::timestamp_ns now);
  const ObstacleStopParams& params() const { return p_; }
  const ObstacleAhead& last() const { return last_; }

 private:
  ObstacleStopParams p_;
  ObstacleAhead last_;
  hal::timestamp_ns blind_since_ns_ = -1;
};

}  // namespace robot::control
