#include "app/robotd/device_set.hpp"

#include "app/robotd/robot_devices.hpp"
#include "app/robotd/sim_sensor_suite.hpp"

namespace robot::app {

DeviceSet assemble_devices(const RobotConfig& cfg, RobotDevices& drivers, SimSensorSuite& sim) {
  DeviceSet d;
  d.base = &drivers.base();
  d.inputs = &drivers.inputs();
  if (drivers.imu()) {
    d.imu = {drivers.imu(), Eigen::Isometry3d::Identity(), static_cast<double>(cfg.drivers.mti.rate_hz), true};
  } else if (sim::SimImu* imu = sim.imu()) {
    d.imu = {imu, imu->spec().mount.base_to_link(), imu->spec().rate_hz, false};
  }
  // The simulated sensors' calibration is their spec: what the robot file says of them. A role fed
  // by a real driver has the same calibration (its role keys), and the driver wins the slot.
  if (sim::SimTof* tof = sim.tof()) d.tof = {tof, {tof->intrinsics(), tof->spec().mount.base_to_optical()}, tof->spec().rate_hz};
  if (sim::SimCamera* cam = sim.mono()) d.mono = {cam, {cam->spec().intrinsics(), cam->spec().mount.base_to_optical()}, cam->spec().rate_hz};
  if (sim::SimCamera* cam = sim.forward())
    d.forward = {cam, {cam->spec().intrinsics(), cam->spec().mount.base_to_optical()}, cam->spec().rate_hz};
  if (sim::SimStereoCamera* st = sim.stereo())
    d.stereo = {st, {st->intrinsics(), st->spec().mount.base_to_optical()}, st->spec().baseline_m, st->spec().rate_hz};
  CameraDrivers& cams = drivers.cameras();
  cams.attach_simulation(sim);  // HIL: the twins inside other libraries see the simulated world
  const sim::SensorSpecs& s = cfg.sensors;
  if (hal::TofDevice* tof = cams.tof()) d.tof = {tof, {s.tof.intrinsics(), s.tof.mount.base_to_optical()}, s.tof.rate_hz};
  if (hal::CameraDevice* cam = cams.mono()) d.mono = {cam, {s.mono.intrinsics(), s.mono.mount.base_to_optical()}, s.mono.rate_hz};
  if (hal::CameraDevice* cam = cams.forward())
    d.forward = {cam, {s.forward.intrinsics(), s.forward.mount.base_to_optical()}, s.forward.rate_hz};
  if (hal::StereoCameraDevice* st = cams.stereo())
    d.stereo = {st, {render::CameraIntrinsics::from_hfov(s.stereo.width, s.stereo.height, s.stereo.hfov_rad), s.stereo.mount.base_to_optical()},
                s.stereo.baseline_m, s.stereo.rate_hz};
  return d;
}

}  // namespace robot::app
