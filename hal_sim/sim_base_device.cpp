#include "hal_sim/sim_base_device.hpp"

#include <cmath>
#include <numbers>

namespace robot::sim {

SimBaseDevice::SimBaseDevice(const SimBaseParams& p) : params_(p), noise_(p.seed ^ 0x5EEDBA5EULL) {}

hal::Status SimBaseDevice::configure() noexcept {
  const DiffDriveErrors& e = params_.model.errors;
  if (params_.model.wheel_radius_m <= 0 || params_.model.wheel_separation_m <= 0) return hal::Status::InvalidArgument;
  // Errors a real base could not have (a wheel of zero radius, a track of zero width).
  if (e.enabled && (std::abs(e.wheel_radius_error) + 3 * e.wheel_radius_error_std >= 0.5 ||
                    std::abs(e.track_width_error) + 3 * e.track_width_error_std >= 0.5 || e.turn_slip_per_radps < 0 ||
                    e.max_turn_slip < 0 || e.max_turn_slip >= 1))
    return hal::Status::InvalidArgument;
  model_.configure(params_.model, params_.seed, params_.start);
  return configured();
}

void SimBaseDevice::on_deactivate() noexcept {
  hal::BaseCommand stop{};
  commands_.publish(stop);
}

hal::Status SimBaseDevice::write(const hal::BaseCommand& cmd) noexcept {
  if (!active()) {
    counters_.increment(Counter::NotActiveWrites);
    return hal::Status::NotConfigured;
  }
  commands_.publish(cmd);
  counters_.increment(Counter::Commands);
  return hal::Status::Ok;
}

hal::Status SimBaseDevice::read(hal::WheelState& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  if (!readings_.read(out) || out.sequence == last_read_seq_) return hal::Status::NoData;
  last_read_seq_ = out.sequence;
  counters_.increment(Counter::Readings);
  return hal::Status::Ok;
}

void SimBaseDevice::physics_step(hal::timestamp_ns now, double dt_s) noexcept {
  hal::BaseCommand cmd;
  if (commands_.read(cmd)) {  // any arrival feeds the drive's watchdog, as an RPDO would
    active_cmd_ = cmd;
    last_cmd_rx_ns_ = now;
    timed_out_ = false;
  } else if (!timed_out_ && now - last_cmd_rx_ns_ > hal::from_seconds(params_.drive_timeout_s)) {
    timed_out_ = true;  // the drive's own watchdog: no command, no motion
    counters_.increment(Counter::DriveTimeouts);
  }
  const bool drive = active_cmd_.enable && !timed_out_ && active() && powered_.load(std::memory_order_relaxed);
  model_.step(dt_s, drive ? active_cmd_.wheel_rate_radps[0] : 0.0, drive ? active_cmd_.wheel_rate_radps[1] : 0.0);

  const DiffDriveTruth& t = model_.truth();
  hal::WheelState ws;
  ws.timestamp_ns = now;
  ws.sequence = ++reading_seq_;
  ws.device_id = params_.device_id;
  const double rad_per_count = 2.0 * std::numbers::pi / params_.model.encoder_counts_per_rev;
  for (int i = 0; i < 2; ++i) {
    ws.position_rad[i] = static_cast<double>(t.encoder_counts[i]) * rad_per_count;
    ws.velocity_radps[i] = t.wheel_rate_radps[i] + params_.velocity_noise_radps * noise_.normal();
  }
  readings_.publish(ws);
}

}  // namespace robot::sim
