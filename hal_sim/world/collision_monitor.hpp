#pragma once
// Ground truth for "did the robot touch anything": the robot's footprint (a disc about base_link)
// against the world's walls, boxes, movers and people at the same scenario time the sensors render.
// A contact is counted once when it starts; the clearance is the free gap between the footprint and
// the nearest thing (negative: overlap). Runs on the physics thread, allocation-free after construction.
#include <cstdint>

#include "hal_sim/sim_world.hpp"
#include "hal_sim/sensors/sim_context.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

struct CollisionParams {
  double footprint_radius_m = 0.3;
  double person_radius_m = 0.22;  // torso and arms seen from above
  double robot_height_m = 0.6;    // boxes whose bottom is above this pass over the robot
  double check_rate_hz = 100;
  double moving_mps = 0.05;   // a robot faster than this is driving ...
  double halted_mps = 0.005;  // ... and has halted once slower than this
  double gap_reach_m = 10;    // a halt's gap ahead is sought this far
};

struct CollisionStats {
  std::uint64_t contacts = 0;     // contacts started
  double contact_s = 0;           // time spent touching something
  double min_clearance_m = 1e9;   // smallest gap seen (negative: overlap)
  double first_contact_s = -1;    // scenario time of the first contact, -1: none
  char first_contact_with[32] = "";  // "wall 2", "box 0", "mover 1", "person 0"
  std::uint64_t checks = 0;
  // Where the robot came to rest after driving: the free run ahead of the footprint along its
  // heading (how far it could still have driven before touching something), so a stop is judged by
  // the gap to what it stopped for, not by a wall or box it passed at the side.
  std::uint64_t halts = 0;
  double min_gap_ahead_at_halt_m = 1e9;  // the smallest over the halts (nothing within reach: not counted)
  double last_gap_ahead_at_halt_m = -1;  // the last halt's, -1: nothing within reach or no halt
  char last_halt_facing[32] = "";        // what the last halt's gap ends at ("box 9")
};

// Signed distance from a point to the outline of a rectangle (centre, half sizes, yaw) seen from above.
double rectangle_distance(double px, double py, double cx, double cy, double half_x, double half_y, double yaw_rad);
double segment_distance(double px, double py, double ax, double ay, double bx, double by);

class CollisionMonitor final : public SimSensor {
 public:
  CollisionMonitor(const WorldSpec& world, const SimContext& ctx, const CollisionParams& p);
  void sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept override;
  // The nearest thing's clearance from a footprint centred at (x, y) at scenario time t, and what it is.
  double clearance(double x_m, double y_m, double t_s, int& kind, std::size_t& index) const;
  // How far the footprint can move from (x, y) along yaw before it touches something (at most
  // max_m; max_m itself: nothing within reach), and what it touches.
  double free_run_ahead(double x_m, double y_m, double yaw_rad, double t_s, double max_m, int& kind, std::size_t& index) const;
  const CollisionStats& stats() const { return stats_; }
  const CollisionParams& params() const { return p_; }

 private:
  WorldSpec world_;  // a copy: the monitor outlives whoever built it
  const SimContext& ctx_;
  CollisionParams p_;
  hal::duration_ns period_ns_;
  hal::timestamp_ns next_ns_ = 0, last_ns_ = -1;
  bool touching_ = false;
  bool moving_ = false;
  CollisionStats stats_;
};

}  // namespace robot::sim
