#pragma once
// The articulated-tracking model of a scenario's arm: the chain the simulator poses and renders
// (joint 0 the base yaw, each later joint pitching its link), its links' boxes and texture as the
// world draws them, the default feature points. The camera is left for the caller to fill in.
#include "estimation/articulated_tracking/arm_model.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

// Throws WorldError for an unknown texture name.
articulated::ArmModel arm_model_of(const WorldSpec& world, std::size_t arm_index);

}  // namespace robot::sim
