#pragma once
// A simulated MTi-class IMU on the robot: rate of turn and specific force in imu_link with white
// noise (from the noise densities), bias random walk, saturation at the range, and the true
// orientation. Samples queue up for the reader (no sample is lost unless the queue overflows).
// Sampled on the physics thread (a SimSensor of the world), on its own regular clock as an MTi
// samples: a loop of its own would wake late under load and pair the truth of one instant with
// the stamp of another.
#include <span>

#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/hal/device.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/sim_rng.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::sim {

class SimImu final : public hal::DeviceBase<hal::ImuDevice>, public SimSensor {
 public:
  enum class Counter : std::uint8_t { Samples, Overflows, Saturated, kCount };
  SimImu(const ImuSpec& spec, std::uint64_t seed);
  const char* name() const noexcept override { return spec_.name.c_str(); }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::ImuSample& out) noexcept override;

  void capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept;
  // Physics step: a sample at every period of spec.rate_hz, from the first step after activation.
  void sim_step(hal::timestamp_ns now, const GroundTruth& truth) noexcept override;
  const ImuSpec& spec() const { return spec_; }
  // Current true gyro bias (rad/s) for ground truth.
  const double* gyro_bias() const { return gyro_bias_; }

 private:
  ImuSpec spec_;
  SimRng rng_;
  hal::SpscQueue<hal::ImuSample, 512> queue_;
  double gyro_bias_[3] = {0, 0, 0};
  double accel_bias_[3] = {0, 0, 0};
  double last_yaw_ = 0;
  hal::timestamp_ns last_ns_ = -1;
  hal::timestamp_ns next_sample_ns_ = -1;
  std::uint32_t seq_ = 0;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{{"samples", "queue_overflows", "saturated"}};
};

}  // namespace robot::sim
