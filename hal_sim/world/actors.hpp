#pragma once
// Moving things in the world, as functions of time: the same t gives the same pose in every sensor
// and every run. People walk their scripted paths, delayed by the time they spent waiting for the
// robot (PersonWaits, written by PedestrianYielding on the physics thread; empty without one).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "estimation/articulated_tracking/arm_model.hpp"
#include "estimation/render/scene.hpp"
#include "hal_sim/world/person_waits.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

struct PersonState {
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double vx_mps = 0, vy_mps = 0;
  bool walking = false;
  bool waiting = false;  // stands waiting for the robot to clear its way
  double script_s = 0;   // scenario time less the time spent waiting: where the script has got to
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
  // Person i at scenario time t, waits included.
  PersonState person(std::size_t i, double t_s) const;
  // Person i where the script has them after script_s (the scenario time of a person who never waits).
  PersonState scripted(std::size_t i, double script_s) const;
  ArmState arm(std::size_t i, double t_s) const;
  std::array<double, 2> mover(std::size_t i, double t_s) const;
  // Appends every actor's rectangles at time t (out should have capacity: see max_rects()).
  void rects_at(double t_s, std::vector<render::TexturedRect>& out) const;
  std::size_t max_rects() const;
  std::size_t people() const { return spec_.people.size(); }
  std::size_t arms() const { return spec_.arms.size(); }
  const PersonSpec& person_spec(std::size_t i) const { return spec_.people[i]; }
  // The record of waits: read by person(), written by the simulator's physics thread only.
  const PersonWaits& waits() const { return *waits_; }
  PersonWaits& waits() { return *waits_; }
  // Arm i as the articulated tracker models it (the chain and boxes rects_at draws; no camera).
  const articulated::ArmModel& arm_model(std::size_t i) const { return arm_models_[i]; }

 private:
  WorldSpec spec_;
  std::vector<articulated::ArmModel> arm_models_;
  std::unique_ptr<PersonWaits> waits_;
  std::vector<int> person_tex_, arm_tex_, mover_tex_;
  std::vector<double> person_tpm_, arm_tpm_, mover_tpm_;
};

}  // namespace robot::sim
