#include "hal_sim/world/collision_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace robot::sim {

namespace {
enum Kind { kNone = -1, kWall = 0, kBox = 1, kMover = 2, kPerson = 3 };
const char* kind_name(int k) {
  switch (k) {
    case kWall: return "wall";
    case kBox: return "box";
    case kMover: return "mover";
    case kPerson: return "person";
    default: return "nothing";
  }
}
}  // namespace

double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  const double u = len2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - (ax + u * dx), py - (ay + u * dy));
}

double rectangle_distance(double px, double py, double cx, double cy, double half_x, double half_y, double yaw_rad) {
  // Into the rectangle's frame, then the usual box signed distance.
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double lx = c * (px - cx) + s * (py - cy), ly = -s * (px - cx) + c * (py - cy);
  const double qx = std::abs(lx) - half_x, qy = std::abs(ly) - half_y;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return outside + std::min(std::max(qx, qy), 0.0);
}

CollisionMonitor::CollisionMonitor(const WorldSpec& world, const SimContext& ctx, const CollisionParams& p)
    : world_(world), ctx_(ctx), p_(p), period_ns_(hal::period_from_rate_hz(p.check_rate_hz)) {}

double CollisionMonitor::clearance(double x, double y, double t_s, int& kind, std::size_t& index) const {
  double best = 1e9;
  kind = kNone;
  index = 0;
  auto take = [&](double d, int k, std::size_t i) {
    if (d < best) { best = d; kind = k; index = i; }
  };
  for (std::size_t i = 0; i < world_.walls.size(); ++i) {
    const WallSpec& w = world_.walls[i];
    take(segment_distance(x, y, w.from_m[0], w.from_m[1], w.to_m[0], w.to_m[1]), kWall, i);
  }
  for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
    const BoxSpec& b = world_.boxes[i];
    if (b.centre_m[2] - 0.5 * b.size_m[2] > p_.robot_height_m) continue;
    take(rectangle_distance(x, y, b.centre_m[0], b.centre_m[1], 0.5 * b.size_m[0], 0.5 * b.size_m[1], b.yaw_rad), kBox, i);
  }
  if (ctx_.actors) {
    for (std::size_t i = 0; i < world_.movers.size(); ++i) {
      const MoverSpec& m = world_.movers[i];
      const auto xy = ctx_.actors->mover(i, t_s);
      const double yaw = std::atan2(m.to_m[1] - m.from_m[1], m.to_m[0] - m.from_m[0]);
      take(rectangle_distance(x, y, xy[0], xy[1], 0.5 * m.size_m[0], 0.5 * m.size_m[1], yaw), kMover, i);
    }
    for (std::size_t i = 0; i < ctx_.actors->people(); ++i) {
      const PersonState s = ctx_.actors->person(i, t_s);
      take(std::hypot(x - s.x_m, y - s.y_m) - p_.person_radius_m, kPerson, i);
    }
  }
  return best - p_.footprint_radius_m;
}

double CollisionMonitor::free_run_ahead(double x, double y, double yaw, double t_s, double max_m, int& kind, std::size_t& index) const {
  // Sphere tracing: the clearance is the distance the footprint can move in any direction, so it
  // is a safe step along the heading too.
  const double c = std::cos(yaw), s = std::sin(yaw);
  double run = 0;
  for (int i = 0; i < 1000 && run < max_m; ++i) {
    const double d = clearance(x + run * c, y + run * s, t_s, kind, index);
    if (d < 0.002) return run;
    run += d;
  }
  kind = kNone;
  return max_m;
}

void CollisionMonitor::sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (now < next_ns_) return;
  next_ns_ = now + period_ns_;
  const double t = ctx_.scenario_time_s(now);
  int kind = kNone;
  std::size_t index = 0;
  const double c = clearance(truth.pose.x_m, truth.pose.y_m, t, kind, index);
  ++stats_.checks;
  stats_.min_clearance_m = std::min(stats_.min_clearance_m, c);
  const bool touching = c < 0.0;
  if (touching && last_ns_ >= 0) stats_.contact_s += hal::to_seconds(now - last_ns_);
  if (touching && !touching_) {
    ++stats_.contacts;
    if (stats_.first_contact_s < 0) {
      stats_.first_contact_s = t;
      std::snprintf(stats_.first_contact_with, sizeof stats_.first_contact_with, "%s %zu", kind_name(kind), index);
    }
  }
  touching_ = touching;
  last_ns_ = now;
  const double speed = std::abs(truth.linear_mps);
  if (speed > p_.moving_mps) moving_ = true;
  if (moving_ && speed < p_.halted_mps) {
    moving_ = false;
    ++stats_.halts;
    const double gap = free_run_ahead(truth.pose.x_m, truth.pose.y_m, truth.pose.yaw_rad, t, p_.gap_reach_m, kind, index);
    const bool reached = gap < p_.gap_reach_m;
    stats_.last_gap_ahead_at_halt_m = reached ? gap : -1;
    if (reached) stats_.min_gap_ahead_at_halt_m = std::min(stats_.min_gap_ahead_at_halt_m, gap);
    if (reached) std::snprintf(stats_.last_halt_facing, sizeof stats_.last_halt_facing, "%s %zu", kind_name(kind), index);
    else std::snprintf(stats_.last_halt_facing, sizeof stats_.last_halt_facing, "nothing");
  }
}

}  // namespace robot::sim
