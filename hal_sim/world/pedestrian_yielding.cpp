#include "hal_sim/world/pedestrian_yielding.hpp"

#include <algorithm>
#include <cmath>

namespace robot::sim {

PedestrianYielding::PedestrianYielding(Actors& actors, const SimContext& ctx, const YieldParams& p)
    : actors_(actors), ctx_(ctx), p_(p), period_ns_(hal::period_from_rate_hz(p.check_rate_hz)) {}

bool PedestrianYielding::should_wait(std::size_t i, double script_s, bool waiting, const GroundTruth& truth) const {
  const PersonSpec& spec = actors_.person_spec(i);
  const PersonState here = actors_.scripted(i, script_s), next = actors_.scripted(i, script_s + p_.stride_s);
  const double room = p_.footprint_radius_m + p_.person_radius_m + spec.personal_space_m + (waiting ? p_.resume_margin_m : 0.0);
  // The robot goes on along its arc (constant speed and turn rate); the person walks on along the
  // script, or stands where they are, or stands a stride further on. Nearest approach of each.
  const double x0 = truth.pose.x_m, y0 = truth.pose.y_m, th0 = truth.pose.yaw_rad;
  const double v = truth.linear_mps, w = truth.angular_radps;
  // People see what is ahead of them: a robot behind (catching them up) gets no wait.
  if ((x0 - here.x_m) * std::cos(here.yaw_rad) + (y0 - here.y_m) * std::sin(here.yaw_rad) <= 0) return false;
  double walk_min = 1e9, stand_min = 1e9, next_min = 1e9;
  const int n = static_cast<int>(std::ceil(p_.look_ahead_s / p_.sample_s));
  for (int k = 0; k <= n; ++k) {
    const double s = k * p_.sample_s;
    double rx = x0 + v * s * std::cos(th0), ry = y0 + v * s * std::sin(th0);
    if (std::abs(w) > 1e-6) {
      rx = x0 + v / w * (std::sin(th0 + w * s) - std::sin(th0));
      ry = y0 - v / w * (std::cos(th0 + w * s) - std::cos(th0));
    }
    const PersonState ahead = actors_.scripted(i, script_s + s);
    walk_min = std::min(walk_min, std::hypot(ahead.x_m - rx, ahead.y_m - ry));
    stand_min = std::min(stand_min, std::hypot(here.x_m - rx, here.y_m - ry));
    next_min = std::min(next_min, std::hypot(next.x_m - rx, next.y_m - ry));
  }
  // Wait when walking on runs into the robot's way, another stride would already be in it (people
  // walk up to a robot in the way, they do not stop across the room), and standing keeps more room
  // than walking, by a margin (not so when the robot drives at them: then both lose all the room).
  return walk_min < room && next_min < room && stand_min > walk_min + p_.standing_gain_m;
}

void PedestrianYielding::sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (now < next_ns_) return;
  next_ns_ = now + period_ns_;
  const double t = ctx_.scenario_time_s(now);
  const double dt = last_ns_ >= 0 ? hal::to_seconds(now - last_ns_) : 0.0;
  last_ns_ = now;
  ++stats_.checks;
  PersonWaits& waits = actors_.waits();
  for (std::size_t i = 0; i < actors_.people(); ++i) {
    if (!actors_.person_spec(i).yields_to_robot) continue;
    const bool waiting = waits.waiting(i, t);
    if (waiting) stats_.wait_s += dt;
    const double script_s = t - waits.waited_s(i, t);
    // Only a walker yields: someone standing (a pause in the script, the end of the path) stays put.
    const bool walks_on = actors_.scripted(i, script_s).walking;
    const bool wait = walks_on && should_wait(i, script_s, waiting, truth);
    if (wait && !waiting) {
      if (waits.begin(i, t)) ++stats_.waits;
    } else if (!wait && waiting) {
      waits.end(i, t);
    }
  }
}

}  // namespace robot::sim
