#pragma once
// The person-following law: v = k1 (d - d_desired), omega = k2 phi on the tracked person's
// distance d and bearing phi (base frame), as published, plus a feed-forward of the person's own
// speed along the line of sight (the published law alone lags a walker by v / k1: 1 m at 0.8 m/s
// with k1 = 0.8), capped so that the robot could still stop at the desired distance if the person
// stopped dead. Nearer than d_desired the law backs the robot off (a person who stops short of a
// decelerating robot, or steps towards it, is given back the distance); the reverse speed is not
// capped here but by the unicycle controller's max_reverse_speed_mps (0 on a robot that must not
// back up) and the safety supervisor's reverse clamp -- reversing is blind with a forward camera,
// so it stays slow. The result is a wish; the unicycle controller's limits and the safety
// supervisor shape it downstream.
// It never drives towards a target it is not confident about: an observation that is missing,
// stale or under min_confidence holds the speed at zero (nor does it back away from a person it
// does not see). Lost (no confident observation for lost_after_s): the robot stands and turns
// towards the last bearing (by that bearing plus a margin), then waits; after give_up_s it gives
// up and holds still until the person is seen again.
// Pure: no allocation, no I/O, time only from the caller.
#include <cstdint>

namespace robot::control {

struct PersonFollowerParams {
  double desired_distance_m = 2.0;
  double k_distance_per_s = 0.8;   // k1
  double k_bearing_per_s = 2.0;    // k2
  double feed_forward = 1.0;       // x the person's estimated radial speed (0: the published law)
  double speed_filter_s = 0.3;     // time constant of that estimate
  double braking_decel_mps2 = 0.6; // the approach is capped so the robot can stop at d_desired if the person stops
  double min_confidence = 0.6;
  double lost_after_s = 0.5;
  double lost_turn_rate_radps = 0.5;
  double lost_sweep_margin_rad = 0.3;
  double give_up_s = 10.0;
  double too_close_m = 1.2;        // nearer: no forward speed at all (only the law's backing off)
  double bearing_deadband_rad = 0.02;
};

struct FollowObservation {
  std::int64_t timestamp_ns = 0;
  bool valid = false;       // a target estimate exists this frame
  double distance_m = 0;    // base frame, to the person's centre
  double bearing_rad = 0;   // positive to the left
  double confidence = 0;    // the tracker's, 0..1
  double robot_speed_mps = 0;  // the base's measured forward speed at that time
};

enum class FollowMode : std::uint8_t { Waiting, Following, Turning, Searching, GaveUp };
const char* to_string(FollowMode m);

struct FollowCommand {
  double linear_mps = 0, angular_radps = 0;
  bool hold = true;  // stand still (no target yet, gave up)
  FollowMode mode = FollowMode::Waiting;
  double target_speed_mps = 0;  // the feed-forward estimate
};

class PersonFollower {
 public:
  void configure(const PersonFollowerParams& p) {
    p_ = p;
    reset();
  }
  void reset();
  // One control decision at now_ns from the latest observation (which may be older).
  FollowCommand step(std::int64_t now_ns, const FollowObservation& obs) noexcept;
  FollowMode mode() const { return mode_; }
  const PersonFollowerParams& params() const { return p_; }

 private:
  PersonFollowerParams p_;
  FollowMode mode_ = FollowMode::Waiting;
  std::int64_t last_seen_ns_ = -1, last_step_ns_ = -1, last_obs_ns_ = -1;
  double last_bearing_ = 0, last_distance_ = 0, turned_rad_ = 0;
  double target_speed_ = 0;
};

}  // namespace robot::control
