#pragma once
// The simulated sensors of one robot in one scenario: the rendered world they share, each enabled
// sensor as a HAL device, and a loop per sensor at its own rate. Built once at start-up.
#include <memory>
#include <vector>

#include "app/config/robot_config.hpp"
#include "app/robotd/sim_sensor_loop.hpp"
#include "app/runtime/loop_runner.hpp"
#include "estimation/render/scene.hpp"
#include "hal_sim/sensors/sim_camera.hpp"
#include "hal_sim/sensors/sim_imu.hpp"
#include "hal_sim/sensors/sim_stereo_camera.hpp"
#include "hal_sim/sensors/sim_tof.hpp"
#include "hal_sim/sim_world.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/collision_monitor.hpp"
#include "hal_sim/world/pedestrian_yielding.hpp"

namespace robot::app {

class SimSensorSuite {
 public:
  // Throws sim::WorldError if the scenario's world cannot be built.
  SimSensorSuite(const RobotConfig& cfg, sim::SimWorld& world);
  // configure + activate every sensor; empty string or what failed.
  std::string start();
  void stop();
  std::vector<runtime::LoopRunner*> runners();

  sim::SimCamera* mono() { return mono_.get(); }
  sim::SimCamera* forward() { return forward_.get(); }
  sim::SimStereoCamera* stereo() { return stereo_.get(); }
  sim::SimTof* tof() { return tof_.get(); }
  sim::SimImu* imu() { return imu_.get(); }
  // Every enabled sensor, for reports and status (null entries skipped).
  std::vector<const hal::Device*> devices() const {
    std::vector<const hal::Device*> out;
    for (const hal::Device* d : devices_) out.push_back(d);
    return out;
  }
  const render::Scene& scene() const { return scene_; }
  const sim::Actors& actors() const { return *actors_; }
  const sim::SimContext& context() const { return ctx_; }
  // Real time: the scenario starts with the loops (its actors and lighting run on scenario time);
  // before any sensor loop runs.
  void set_scenario_start(hal::timestamp_ns t) {
    ctx_.start_ns = t;
    for (const auto& l : scenario_listeners_) l.fn(l.user, t);
    for (sim::SimCamera* c : {mono_.get(), forward_.get()})
      if (c) c->set_scenario_start(t);
    if (stereo_) stereo_->set_scenario_start(t);
    if (tof_) tof_->set_scenario_start(t);
  }
  // Something outside the suite that renders the same world (a HIL twin inside another library,
  // the fake libmesasr.so) and starts its scenario with the suite's. Start-up only.
  using ScenarioStartListener = void (*)(void* user, hal::timestamp_ns start);
  void on_scenario_start(ScenarioStartListener fn, void* user) { scenario_listeners_.push_back({fn, user}); }
  // Ground truth of the robot's footprint touching the world (checked on the physics thread).
  const sim::CollisionMonitor& collisions() const { return *collisions_; }
  // The people who waited for the robot (physics thread, before the collision check).
  const sim::PedestrianYielding& yielding() const { return *yielding_; }

 private:
  template <typename Sensor>
  void add_loop(Sensor& s, double rate_hz, sim::SimWorld& world);

  render::Scene scene_;
  std::unique_ptr<sim::Actors> actors_;
  sim::SimContext ctx_;
  std::unique_ptr<sim::SimCamera> mono_, forward_;
  std::unique_ptr<sim::SimStereoCamera> stereo_;
  std::unique_ptr<sim::SimTof> tof_;
  std::unique_ptr<sim::SimImu> imu_;
  std::unique_ptr<sim::PedestrianYielding> yielding_;
  std::unique_ptr<sim::CollisionMonitor> collisions_;
  std::vector<std::unique_ptr<runtime::LoopBody>> bodies_;
  std::vector<std::unique_ptr<runtime::LoopRunner>> runners_;
  std::vector<hal::Device*> devices_;
  struct Listener {
    ScenarioStartListener fn;
    void* user;
  };
  std::vector<Listener> scenario_listeners_;
};

}  // namespace robot::app
