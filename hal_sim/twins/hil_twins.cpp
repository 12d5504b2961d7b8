#include "hal_sim/twins/hil_twins.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace robot::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

HilTwins::HilTwins(const HilTwinParams& p, SimWorld& world)
    : p_(p), world_(world), truth_(world.add_truth_subscriber()),
      rad_per_count_(kTwoPi / (p.counts_per_motor_rev * p.gear_ratio)) {
  if (p.drive_twins) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0)
      throw std::runtime_error(std::string("HIL CAN bus: socketpair: ") + std::strerror(errno));
    robot_fd_ = fds[0];
    drives_ = std::make_unique<Cia402DriveTwin>(fds[1], std::vector<std::uint8_t>{p.left_node, p.right_node});
  }
  if (!p.mti_link.empty()) {
    MtiTwinOptions o;
    o.generation = p.mti_generation;
    mti_ = std::make_unique<MtiTwin>(p.mti_link, o);
    if (!mti_->ok()) throw std::runtime_error("HIL IMU: cannot create the MTi pty at " + p.mti_link);
    imu_ = std::make_unique<SimImu>(p.imu, p.seed ^ 0x4d5469ULL);
  }
  // The e-stop chain starts released; the scenario presses it.
  lines_.add_line(p.estop_line, !p.estop_pressed_level);
  if (!p.motor_enable_line.empty()) lines_.add_line(p.motor_enable_line);
  if (!p.enable_line.empty()) lines_.add_line(p.enable_line, true);
  if (!p.reset_line.empty()) lines_.add_line(p.reset_line);
  if (!p.led_line.empty()) lines_.add_line(p.led_line);
}

HilTwins::~HilTwins() {
  if (robot_fd_ >= 0) ::close(robot_fd_);
}

int HilTwins::take_robot_can_fd() {
  const int fd = robot_fd_;
  robot_fd_ = -1;
  return fd;
}

const std::string& HilTwins::mti_path() const {
  static const std::string none;
  return mti_ ? mti_->path() : none;
}

std::string HilTwins::start() {
  hal::Device* devices[] = {&world_.base(), imu_.get()};
  for (hal::Device* d : devices) {
    if (!d) continue;
    hal::Status s = d->configure();
    if (s == hal::Status::Ok) s = d->activate();
    if (s != hal::Status::Ok) return std::string("HIL twin ") + d->name() + ": " + hal::to_string(s);
  }
  return {};
}

void HilTwins::stop() {
  world_.base().deactivate();
  if (imu_) imu_->deactivate();
}

void HilTwins::step(hal::timestamp_ns now) noexcept {
  if (drives_) step_drives(now);
  step_imu(now);

  // The scenario's e-stop and reset button on their lines (an edge only when they change); the
  // motor-enable output powers the simulated motors, as the contactor does on the robot.
  const bool pressed = world_.inputs().estop_pressed();
  lines_.set_input(p_.estop_line, pressed ? p_.estop_pressed_level : !p_.estop_pressed_level);
  if (!p_.reset_line.empty()) lines_.set_input(p_.reset_line, world_.inputs().reset_pressed());
  if (!p_.motor_enable_line.empty()) world_.inputs().set_motor_enable(lines_.output_level(p_.motor_enable_line));
}

void HilTwins::step_drives(hal::timestamp_ns now) noexcept {
  // 1. The drives hear the master (RPDOs, SYNC, SDO) and answer.
  drives_->step(now);

  // 2. The motor speeds the drives' profiles ask for (the target ramped, or a quick stop's ramp
  // to zero) drive the simulated base.
  const std::uint8_t nodes[2] = {p_.left_node, p_.right_node};
  const int signs[2] = {p_.left_sign, p_.right_sign};
  hal::BaseCommand cmd;
  cmd.timestamp_ns = now;
  cmd.sequence = ++seq_;
  cmd.enable = true;
  for (int i = 0; i < 2; ++i) cmd.wheel_rate_radps[i] = drives_->motor_speed(nodes[i]) * signs[i] * rad_per_count_;
  world_.base().write(cmd);

  // 3. The base's encoders become the drives' position actual and velocity actual.
  hal::WheelState ws;
  if (world_.base().read(ws) == hal::Status::Ok) {
    for (int i = 0; i < 2; ++i) {
      const double v = ws.velocity_radps[i] * signs[i] / rad_per_count_;
      drives_->set_actual(nodes[i], ws.position_rad[i] * signs[i] / rad_per_count_,
                          static_cast<std::int32_t>(std::lround(std::isfinite(v) ? v : 0.0)));
    }
  }
}

void HilTwins::step_imu(hal::timestamp_ns now) noexcept {
  // The IMU sees the true motion at its own rate; the MTi twin streams it at the rate the driver
  // configured. A sample is taken at the newest truth's instant (as app/robotd/sim_sensor_loop.hpp
  // says why), once per truth.
  if (mti_) {
    if (truth_.read(imu_truth_)) {
      if (next_imu_ < 0) next_imu_ = now;
      if (now >= next_imu_ && imu_truth_.timestamp_ns > imu_captured_ns_) {
        imu_->capture(imu_truth_.timestamp_ns, imu_truth_);
        imu_captured_ns_ = imu_truth_.timestamp_ns;
        next_imu_ += hal::period_from_rate_hz(p_.imu.rate_hz);
      }
    }
    hal::ImuSample s;
    while (imu_->read(s) == hal::Status::Ok) imu_sample_ = s;
    mti_->step(now, imu_sample_);
  }
}

}  // namespace robot::sim
