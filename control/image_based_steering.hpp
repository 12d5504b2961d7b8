#pragma once
// The steering law of visual path following (Segvic et al. 2009), Phi = -a (Xc - Xn) - b (Xn - Xnn):
// a feedback term on the feature centroid in the current image against the next key image, and
// a feed-forward of the turn the taught path makes. Two refinements, both from running it:
//  * The centroid is compared with the next key image's brought to the robot's progress along
//    the segment (Xp + p (Xn - Xp), Xp the previous key image's): driving straight towards a key
//    image moves an unevenly spread set of features outwards, so Xc - Xn is not zero on the
//    taught path (15-20 px between the buildings of the simulated loop) and the law settled 1.6 m
//    beside it. On the path with the taught heading the error is now zero; a heading error shifts
//    every feature alike and a lateral offset shifts them by their parallax, so both steer back
//    (the offset decays over a distance of the order of the features' depth: with the simulated
//    loop's far facades the 0.6 m start offset took 40 m). A third term therefore steers towards
//    the taught line over a look-ahead distance, the offset taken from the pose the three-view
//    geometry gives (scale-free: both in the map's units).
//  * The feed-forward is the taught turn as a yaw rate: the segment's rotation (from the map's
//    geometry) times the rate the robot progresses along it, so it follows the taught curvature at
//    any speed; the centroid difference of the next two key images also carries their expansion,
//    which on a straight segment commanded a turn.
// Phi becomes the yaw rate through yaw_rate_per_rad; the speed drops where the taught path turns
// (|turn| of this or the next segment above turn_threshold_rad), a turn on the spot is turned on
// the spot, and the robot stands still while not localised or once the goal is reached.
// Pure function, no state.
#include <algorithm>
#include <cmath>

namespace robot::control {

struct ImageSteeringParams {
  double a = 1.0;                 // on the centroid error
  double b = 1.0;                 // on the feed-forward turn
  double c = 0.3;                 // on the lateral offset seen over the look-ahead distance
  double yaw_rate_per_rad = 1.5;  // 1/s
  double cruise_speed_mps = 0.9;
  double turn_speed_mps = 0.5;
  double turn_threshold_rad = 0.15;  // a segment turning more than this is a turn
  double spot_turn_radps = 0.6;   // turning on the spot, where the taught path did
  double max_yaw_rate_radps = 0.8;
};

struct ImageSteeringInput {
  bool localised = false;
  bool goal_reached = false;
  double centroid_error_px = 0;     // Xc minus the next key image's centroid at this progress
  double feed_forward_radps = 0;    // the taught turn rate at the robot's progress rate
  double turn_ahead_rad = 0;        // largest |turn| of this segment and the next
  double lateral_over_lookahead = 0;  // offset right of the taught path / look-ahead distance
  int turn_on_spot = 0;             // +1 / -1: this segment is a turn on the spot (left / right)
  double fx_px = 1;                 // focal length
};

struct ImageSteeringCommand {
  double steering_rad = 0;       // Phi
  double linear_mps = 0, angular_radps = 0;
  bool hold = true, done = false, in_turn = false;
};

inline ImageSteeringCommand image_based_steering(const ImageSteeringParams& p, const ImageSteeringInput& in) {
  ImageSteeringCommand c;
  c.done = in.goal_reached;
  if (!in.localised || in.goal_reached || !(in.fx_px > 0)) return c;  // hold: stand still
  const double err = std::atan2(in.centroid_error_px, in.fx_px);
  const double ff = p.yaw_rate_per_rad > 0 ? in.feed_forward_radps / p.yaw_rate_per_rad : 0.0;
  c.steering_rad = -p.a * err + p.b * ff + p.c * std::atan(in.lateral_over_lookahead);
  if (!std::isfinite(c.steering_rad)) return c;
  c.in_turn = in.turn_on_spot != 0 || std::abs(in.turn_ahead_rad) > p.turn_threshold_rad;
  c.linear_mps = in.turn_on_spot != 0 ? 0.0 : c.in_turn ? std::min(p.turn_speed_mps, p.cruise_speed_mps) : p.cruise_speed_mps;
  const double w = in.turn_on_spot != 0 ? in.turn_on_spot * p.spot_turn_radps - p.yaw_rate_per_rad * p.a * err
                                        : p.yaw_rate_per_rad * c.steering_rad;
  c.angular_radps = std::clamp(w, -p.max_yaw_rate_radps, p.max_yaw_rate_radps);
  c.hold = false;
  return c;
}

}  // namespace robot::control
