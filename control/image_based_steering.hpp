#pragma once
// The steering law of visual path following (Segvic et al. 2009): with Xc the mean image x of
// the tracked features now, Xn that of the same features in the next key image and Xnn that of
// the next segment's features in the key image after it,
//     Phi = -a (Xc - Xn) - b (Xn - Xnn)       (angles: pixel differences over the focal length)
// The first term turns the robot until the view matches the next key image; the second is the
// feed-forward of the turn the taught path makes there. Phi becomes the yaw rate through
// yaw_rate_per_rad; the speed drops in a turn (|feed-forward| or |Phi| above turn_threshold_rad)
// and is zero while not localised or once the goal is reached. Pure function, no state.
#include <algorithm>
#include <cmath>

namespace robot::control {

struct ImageSteeringParams {
  double a = 1.0;                 // on the centroid error
  double b = 1.0;                 // on the feed-forward turn
  double yaw_rate_per_rad = 1.5;  // 1/s
  double cruise_speed_mps = 0.9;
  double turn_speed_mps = 0.5;
  double turn_threshold_rad = 0.06;
  double max_yaw_rate_radps = 0.8;
};

struct ImageSteeringInput {
  bool localised = false;
  bool goal_reached = false;
  double centroid_error_px = 0;  // Xc - Xn
  double feed_forward_px = 0;    // Xn - Xnn
  double fx_px = 1;              // focal length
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
  const double err = std::atan2(in.centroid_error_px, in.fx_px), ff = std::atan2(in.feed_forward_px, in.fx_px);
  c.steering_rad = -p.a * err - p.b * ff;
  if (!std::isfinite(c.steering_rad)) return c;
  c.in_turn = std::abs(ff) > p.turn_threshold_rad || std::abs(c.steering_rad) > p.turn_threshold_rad;
  c.linear_mps = c.in_turn ? std::min(p.turn_speed_mps, p.cruise_speed_mps) : p.cruise_speed_mps;
  c.angular_radps = std::clamp(p.yaw_rate_per_rad * c.steering_rad, -p.max_yaw_rate_radps, p.max_yaw_rate_radps);
  c.hold = false;
  return c;
}


}  // namespace robot::control
