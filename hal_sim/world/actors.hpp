#pragma once
// Moving things in the world, as pure functions of time: the same t gives the same pose in every
// sensor and every run, and sensors on different threads never share mutable actor state.
#include <array>
#include <cstdint>
#include <vector>

#include "estimation/articulated_tracking/arm_model.hpp"
#include "estimation/render/scene.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

struct PersonState {
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double vx_mps = 0, vy_mps = 0;
  bool walking = false;
};

struct ArmState {
  std::array<double, 8> joint_rad{};
  int joints = 0;
};

// Object ids of actors in rendered id masks: people 1000 + i, arms 2000 + i, movers 3000 + i.
constexpr std::uint32_t kPersonIdBase = 1000, kArmIdBase = 2000, kMoverIdBase = 3000;

class Actors {
 public:
  // Resolves texture names once; throws WorldError for an unknown one.
  explicit Actors(const WorldSpec& spec);
  PersonState person(std::size_t i, double t_s) const;
  ArmState arm(std::size_t i, double t_s) const;
  std::array<double, 2> mover(std::size_t i, double t_s) const;
  // Appends every actor's rectangles at time t (out should have capacity: see max_rects()).
  void rects_at(double t_s, std::vector<render::TexturedRect>& out) const;
  std::size_t max_rects() const;
  std::size_t people() const { return spec_.people.size(); }
  std::size_t arms() const { return spec_.arms.size(); }
  // Arm i as the articulated tracker models it (the chain and boxes rects_at draws; no camera).
  const articulated::ArmModel& arm_model(std::size_t i) const { return arm_models_[i]; }

 private:
  WorldSpec spec_;
  std::vector<articulated::ArmModel> arm_models_;
  std::vector<int> person_tex_, arm_tex_, mover_tex_;
  std::vector<double> person_tpm_, arm_tpm_, mover_tpm_;
};

}  // namespace robot::sim
