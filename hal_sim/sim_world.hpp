#pragma once
// The simulated world: owns every simulated device and advances them on the simulator's time.
// Sensors (cameras, ToF, IMU) plug in as SimSensor and are stepped after the base, so each sees the
// pose of the same instant. Ground truth is published through a mailbox for one reader (the recorder).
#include <cstdint>
#include <deque>
#include <vector>

#include "drivers/hal/mailbox.hpp"
#include "hal_sim/sim_base_device.hpp"
#include "hal_sim/sim_digital_inputs.hpp"

namespace robot::sim {

struct GroundTruth {
  std::int64_t timestamp_ns = 0;  // robot monotonic clock, ns
  BasePose pose;
  double linear_mps = 0;
  double angular_radps = 0;
  double linear_accel_mps2 = 0;   // along base x, from the wheels' motion
  double angular_accel_radps2 = 0;
  double distance_m = 0;
};

class SimSensor {
 public:
  virtual ~SimSensor() = default;
  virtual void sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept = 0;
};

struct EStopEvent {
  double at_s = 0;
  double duration_s = 0;
};

// An operator pressing the reset button (for 0.2 s) at a scenario time.
struct ResetEvent {
  double at_s = 0;
};

class SimWorld {
 public:
  explicit SimWorld(const SimBaseParams& base);
  void add_sensor(SimSensor& s) { sensors_.push_back(&s); }            // start-up only
  void set_estop_events(const std::vector<EStopEvent>& e) { estop_events_ = e; }  // start-up only
  void set_reset_events(const std::vector<ResetEvent>& e) { reset_events_ = e; }  // start-up only
  // One physics step ending at `now`.
  void step(hal::timestamp_ns now) noexcept;

  SimBaseDevice& base() { return base_; }
  SimDigitalInputs& inputs() { return inputs_; }
  hal::Mailbox<GroundTruth>& ground_truth() { return truth_out_; }
  // Another reader of ground truth (each mailbox has one reader); start-up only.
  hal::Mailbox<GroundTruth>& add_truth_subscriber() { return subscribers_.emplace_back(); }

 private:
  SimBaseDevice base_;
  SimDigitalInputs inputs_;
  std::vector<SimSensor*> sensors_;
  std::vector<EStopEvent> estop_events_;
  std::vector<ResetEvent> reset_events_;
  hal::Mailbox<GroundTruth> truth_out_;
  std::deque<hal::Mailbox<GroundTruth>> subscribers_;  // deque: references stay valid
  double last_v_ = 0, last_w_ = 0;
  hal::timestamp_ns last_ns_ = -1;
  hal::timestamp_ns start_ns_ = 0;
};

}  // namespace robot::sim
