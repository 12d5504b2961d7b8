#include "app/robotd/sim_sensor_suite.hpp"

#include "hal_sim/world/world_builder.hpp"

namespace robot::app {

SimSensorSuite::SimSensorSuite(const RobotConfig& cfg, sim::SimWorld& world)
    : scene_(sim::build_world(cfg.world)), actors_(std::make_unique<sim::Actors>(cfg.world)) {
  ctx_.scene = &scene_;
  ctx_.actors = actors_.get();
  ctx_.lighting = cfg.world.lighting;
  ctx_.start_ns = 0;
  ctx_.seed = cfg.sim.seed;
  const sim::SensorSpecs& s = cfg.sensors;
  // A role fed by a real driver (sensors.<role>.driver) is not rendered here.
  const SensorDrivers& d = cfg.drivers.sensors;
  if (s.mono.enabled && d.mono.simulated()) {
    mono_ = std::make_unique<sim::SimCamera>(s.mono, ctx_);
    add_loop(*mono_, s.mono.rate_hz, world);
  }
  if (s.forward.enabled && d.forward.simulated()) {
    forward_ = std::make_unique<sim::SimCamera>(s.forward, ctx_);
    add_loop(*forward_, s.forward.rate_hz, world);
  }
  if (s.stereo.enabled && d.stereo.simulated()) {
    stereo_ = std::make_unique<sim::SimStereoCamera>(s.stereo, ctx_);
    add_loop(*stereo_, s.stereo.rate_hz, world);
  }
  if (s.tof.enabled && d.tof.simulated()) {
    tof_ = std::make_unique<sim::SimTof>(s.tof, ctx_);
    add_loop(*tof_, s.tof.rate_hz, world);
  }
  // An IMU fed by its driver (imu.driver xsens; on HIL the MTi twin has its own) is not simulated here.
  if (s.imu.enabled && cfg.drivers.imu_driver == "none") {
    imu_ = std::make_unique<sim::SimImu>(s.imu, cfg.sim.seed);
    world.add_sensor(*imu_);  // sampled on the physics thread (sim_imu.hpp says why)
    devices_.push_back(imu_.get());
  }
  sim::CollisionParams cp;
  cp.footprint_radius_m = cfg.base.footprint_radius_m;
  // People decide whether to wait before the contact check of the same instant looks at them.
  sim::YieldParams yp;
  yp.footprint_radius_m = cp.footprint_radius_m;
  yp.person_radius_m = cp.person_radius_m;
  yielding_ = std::make_unique<sim::PedestrianYielding>(*actors_, ctx_, yp);
  world.add_sensor(*yielding_);
  collisions_ = std::make_unique<sim::CollisionMonitor>(cfg.world, ctx_, cp);
  world.add_sensor(*collisions_);
}

template <typename Sensor>
void SimSensorSuite::add_loop(Sensor& s, double rate_hz, sim::SimWorld& world) {
  bodies_.push_back(std::make_unique<SimSensorLoop<Sensor>>(s, world.add_truth_subscriber()));
  runtime::LoopConfig c;
  c.name = s.name();  // the device owns the string
  c.rate_hz = rate_hz;
  c.warmup_cycles = static_cast<std::uint64_t>(std::ceil(rate_hz));
  c.realtime_critical = false;
  runners_.push_back(std::make_unique<runtime::LoopRunner>(*bodies_.back(), c));
  devices_.push_back(&s);
}

std::string SimSensorSuite::start() {
  for (hal::Device* d : devices_) {
    hal::Status st = d->configure();
    if (st == hal::Status::Ok) st = d->activate();
    if (st != hal::Status::Ok) return std::string(d->name()) + ": " + hal::to_string(st);
  }
  return {};
}

void SimSensorSuite::stop() {
  for (hal::Device* d : devices_) d->deactivate();
}

std::vector<runtime::LoopRunner*> SimSensorSuite::runners() {
  std::vector<runtime::LoopRunner*> out;
  for (auto& r : runners_) out.push_back(r.get());
  return out;
}

}  // namespace robot::app
