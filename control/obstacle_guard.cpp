#include "control/obstacle_guard.hpp"

#include <algorithm>
#include <cmath>

namespace robot::control {

ObstacleGuardState ObstacleGuard::evaluate(hal::timestamp_ns now) {
  ObstacleGuardState s;
  if (!p_.enabled) return s;
  const bool fresh = last_.timestamp_ns > 0 && now - last_.timestamp_ns <= hal::from_seconds(p_.timeout_s) &&
                     last_.timestamp_ns <= now + hal::from_seconds(p_.timeout_s);
  if (!fresh || !last_.healthy || !std::isfinite(last_.clearance_m)) {
    s.blind = true;
    s.speed_cap_mps = p_.blind_speed_mps;
    if (blind_since_ns_ < 0) blind_since_ns_ = now;
    if (now - blind_since_ns_ > hal::from_seconds(p_.blind_stop_after_s)) {
      s.blind_stop = true;
      s.speed_cap_mps = 0;
    }
  } else {
    blind_since_ns_ = -1;
  }
  if (fresh && last_.healthy && last_.found && std::isfinite(last_.clearance_m)) {
    const double room = std::max(0.0, last_.clearance_m - p_.stop_distance_m);
    s.speed_cap_mps = std::min(s.speed_cap_mps, std::sqrt(2.0 * p_.decel_mps2 * room));
  }
  s.stopping = s.speed_cap_mps < 1e-3;
  return s;
}

}  // namespace robot::control
