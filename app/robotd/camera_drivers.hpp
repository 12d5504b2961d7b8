#pragma once
// The real drivers that feed the robot file's camera roles (sensors.<role>.driver): the SR3000
// (libmesasr through dlopen) for `tof`, V4L2 in-process, and Aravis, dc1394 and the Bumblebee2
// through their plugins (camera_plugin.hpp). A role whose driver is `sim` is the simulator's and
// gets nothing here. Under hil.enabled the SR3000 driver loads hal_sim's fake libmesasr.so (from
// <exe>/../lib/fake_mesasr unless the file gives a path) and the camera plugged into it sees the
// simulated world; an Aravis role talks to whatever GigE camera it names (on a HIL bench, Aravis's
// arv-fake-gv-camera-0.8 -i 127.0.0.1).
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "app/config/robot_config.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/mailbox.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::drivers::sr3000 { class Sr3000Camera; }
namespace robot::drivers::v4l2 { class V4l2Camera; class SystemV4l2Io; }

namespace robot::app {

class SimSensorSuite;

class CameraDrivers {
 public:
  // Builds the devices (loading plugins); throws std::runtime_error naming the role, the driver
  // and what is missing (a plugin this robotd was built without, say).
  CameraDrivers(const RobotConfig& cfg, sim::SimWorld& world, const hal::Clock& clock);
  ~CameraDrivers();
  CameraDrivers(const CameraDrivers&) = delete;
  CameraDrivers& operator=(const CameraDrivers&) = delete;

  // HIL: the simulated world the fake SR3000 sees (and follows to its scenario start).
  void attach_simulation(SimSensorSuite& sim);
  // Configures and activates every role's driver; empty, or the role and why (naming a missing library).
  std::string start();
  void stop();

  hal::CameraDevice* mono() { return mono_.get(); }
  hal::CameraDevice* forward() { return forward_.get(); }
  hal::StereoCameraDevice* stereo() { return stereo_.get(); }
  hal::TofDevice* tof();
  // (role, device) of every driver-fed role, for the report.
  std::vector<std::pair<const char*, const hal::Device*>> devices() const;

 private:
  struct HilTof;
  std::unique_ptr<hal::CameraDevice> make_camera(SensorRole role, const sim::CameraSpec& spec);
  std::string plug_hil_tof();

  const RobotConfig& cfg_;
  const hal::Clock& clock_;
  std::unique_ptr<drivers::v4l2::SystemV4l2Io> v4l2_io_;
  std::vector<drivers::v4l2::V4l2Camera*> v4l2_cameras_;  // polled by v4l2_thread_
  std::unique_ptr<hal::CameraDevice> mono_, forward_;
  std::unique_ptr<hal::StereoCameraDevice> stereo_;
  std::unique_ptr<drivers::sr3000::Sr3000Camera> tof_;
  std::unique_ptr<HilTof> hil_tof_;
  std::atomic<bool> v4l2_stop_{false};
  std::thread v4l2_thread_;
};

}  // namespace robot::app
