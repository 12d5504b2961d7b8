#pragma once
// The obstacle map kept on the features' current estimates. A feature goes into the map once it
// has converged (SceneReconstructor::newly_converged); from then on, every update that carries its
// estimate into another cell, or across the obstacle height, moves its contribution with it. Why:
// the map lies in the odom frame and the odometry drifts. A point mapped 2 m ahead and frozen there
// is off, by the time the robot reaches it, by what the odometry's heading drifted on the way
// (0.1-0.2 m sideways on corridor_blocked seed 1, where the heading drifts 13 degrees in 9 m), while
// the feature's filter, updated with the current poses, follows. A feature that is retired (its
// slot freed or reused) leaves its last contribution in the map. Allocation-free after configure().
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/scene_reconstruction/feature_pool.hpp"
#include "estimation/scene_reconstruction/obstacle_grid.hpp"

namespace robot::scene {

class FeatureMapLink {
 public:
  void configure(int pool_capacity);
  void reset();
  // After each SceneReconstructor::step, with its features() and newly_converged(): the mapped
  // features updated in that step are moved, the newly converged added. Returns how many were added.
  int update(std::span<const SceneFeature> features, std::span<const std::int32_t> newly_converged, ObstacleGrid& map,
             const Eigen::Isometry3d& T_odom_world = Eigen::Isometry3d::Identity());

  std::uint64_t moved() const { return moved_; }        // contributions moved to another cell or class
  int live() const;                                     // features whose contribution still follows them

 private:
  struct Link {
    std::uint32_t id = 0;  // the feature (SceneFeature::id) whose contribution this is; 0: none
    GridContribution c;
  };
  std::vector<Link> links_;  // per pool slot
  std::uint64_t moved_ = 0;
};

}  // namespace robot::scene
