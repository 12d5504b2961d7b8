#include "app/robotd/truth_driver.hpp"

namespace robot::app {

TruthDriver::TruthDriver(hal::Mailbox<sim::GroundTruth>& truth, hal::Mailbox<SteeringCommand>& steering,
                         const std::vector<control::Waypoint>& waypoints, const control::MissionParams& mission,
                         const control::UnicycleGains& gains, const control::UnicycleLimits& limits, double rate_hz)
    : truth_(truth), steering_(steering), period_s_(1.0 / rate_hz) {
  mission_.configure(waypoints, mission);
  controller_.configure(gains, limits);
}

void TruthDriver::step(hal::timestamp_ns now) noexcept {
  if (truth_.read(last_)) have_truth_ = true;
  SteeringCommand cmd;
  cmd.timestamp_ns = now;
  if (have_truth_) {
    const control::Pose2d pose{last_.pose.x_m, last_.pose.y_m, last_.pose.yaw_rad};
    if (mission_.step(pose)) {
      const control::Waypoint& g = mission_.goal();
      const control::BodyVelocity v = controller_.go_to_goal(pose, g.x_m, g.y_m, period_s_);
      cmd.linear_mps = v.linear_mps;
      cmd.angular_radps = v.angular_radps;
      cmd.hold = false;
    } else {
      controller_.stop(period_s_);
      cmd.done = mission_.done();
    }
  }
  steering_.publish(cmd);
}

}  // namespace robot::app
