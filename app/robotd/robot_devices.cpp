#include "app/robotd/robot_devices.hpp"

#include <unistd.h>

#include <stdexcept>

#if ROBOT_WITH_GPIOD
#include "drivers/gpio/libgpiod_lines.hpp"
#endif

namespace robot::app {

namespace {
sim::HilTwinParams hil_params(const RobotConfig& cfg) {
  const DriverSettings& d = cfg.drivers;
  sim::HilTwinParams p;
  p.drive_twins = !bus_is_unix_socket(d.can_interface);
  p.left_node = d.wheels.left_node;
  p.right_node = d.wheels.right_node;
  p.counts_per_motor_rev = d.wheels.counts_per_motor_rev;
  p.gear_ratio = d.wheels.gear_ratio;
  p.left_sign = d.wheels.left_sign;
  p.right_sign = d.wheels.right_sign;
  if (d.imu_driver == "xsens") p.mti_link = "/tmp/robotd-hil-" + std::to_string(::getpid()) + "-ttyMTi";
  p.mti_generation = d.mti.protocol == drivers::xsens::MtiParams::Protocol::LegacyMtData ? sim::MtiGeneration::Legacy2008
                                                                                       : sim::MtiGeneration::Mti300;
  p.imu = cfg.sensors.imu;
  p.imu.rate_hz = d.mti.rate_hz;
  p.seed = cfg.sim.seed;
  p.estop_line = d.safety_io.estop_line;
  p.estop_pressed_level = d.safety_io.estop_pressed_level;
  p.motor_enable_line = d.safety_io.motor_enable_line;
  p.enable_line = d.safety_io.enable_line;
  p.reset_line = d.safety_io.reset_line;
  p.led_line = d.safety_io.led_line;
  return p;
}
}  // namespace

RobotDevices::RobotDevices(const RobotConfig& cfg, sim::SimWorld& world, const hal::Clock& clock)
    : cfg_(cfg), world_(world), cameras_(cfg, world, clock) {
  const DriverSettings& d = cfg.drivers;
  if (d.hil) hil_ = std::make_unique<sim::HilTwins>(hil_params(cfg), world);

  if (cfg.base.driver == "cia402") {
    can_ = std::make_unique<drivers::socketcan::CanSocket>(clock);
    if (hil_ && !bus_is_unix_socket(d.can_interface)) can_->adopt(hil_->take_robot_can_fd());
    wheels_ = std::make_unique<drivers::canopen::WheelDrives>(d.wheels, *can_, clock);
    base_ = wheels_.get();
  } else {
    base_ = &world.base();
  }

  if (d.imu_driver == "xsens") {
    drivers::xsens::MtiParams p = d.mti;
    if (hil_) p.port = hil_->mti_path();
    mti_ = std::make_unique<drivers::xsens::XsensMti>(p, clock);
  }

  if (d.safety_driver == "gpio") {
    drivers::gpio::GpioLines* lines = nullptr;
    if (hil_) {
      lines = &hil_->lines();
    } else {
#if ROBOT_WITH_GPIOD
      gpio_lines_ = std::make_unique<drivers::gpio::LibgpiodLines>();
      lines = gpio_lines_.get();
#else
      throw std::runtime_error("safety_io.driver gpio: this robotd was built without libgpiod");
#endif
    }
    safety_io_ = std::make_unique<drivers::gpio::SafetyIo>(d.safety_io, *lines, clock);
    inputs_ = safety_io_.get();
  } else {
    inputs_ = &world.inputs();
  }
}

RobotDevices::~RobotDevices() = default;

std::string RobotDevices::start() {
  if (hil_) {
    const std::string err = hil_->start();
    if (!err.empty()) return err;
  }
  const std::string& bus = cfg_.drivers.can_interface;
  if (can_ && bus_is_unix_socket(bus)) {
    if (can_->connect_unix(bus.c_str() + 5) != hal::Status::Ok)
      return "CAN bus '" + bus + "': nobody listens there (start `robot hil-twins --socket " + bus.substr(5) + "` first)";
  } else if (can_ && !hil_ && can_->open(bus.c_str()) != hal::Status::Ok) {
    return "CAN interface '" + bus + "' cannot be opened (is it up? `ip link set " + bus + " up type can bitrate 500000`)";
  }
  hal::Device* devices[] = {base_, inputs_, mti_.get()};
  for (hal::Device* dev : devices) {
    if (!dev) continue;
    hal::Status s = dev->configure();
    if (s == hal::Status::Ok) s = dev->activate();
    if (s != hal::Status::Ok) return std::string(dev->name()) + ": " + hal::to_string(s);
  }
  return cameras_.start();
}

bool RobotDevices::stop() {
  hal::BaseCommand zero{};
  zero.sequence = 0xFFFFFFFFu;
  const bool ok = base_->write(zero) == hal::Status::Ok;
  if (hil_) hil_->step(hal::MonotonicClock().now());  // the drives hear the zero command before the bus goes quiet
  base_->deactivate();
  inputs_->deactivate();
  if (mti_) mti_->deactivate();
  cameras_.stop();
  if (hil_) hil_->stop();
  return ok;
}

}  // namespace robot::app
