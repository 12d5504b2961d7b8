#include "app/config/sim_error_config.hpp"

namespace robot::app {

void read_sim_errors(ConfigMap& m, sim::DiffDriveErrors& e) {
  e.enabled = m.boolean("systematic_errors", e.enabled);
  // All relative to the nominal geometry (0.01 = 1 %). A standard deviation is drawn per seed and
  // limited to 3 sigma, so |error| + 3 sigma stays well below 1 (no wheel of zero radius).
  e.wheel_radius_error = m.number("wheel_radius_error", e.wheel_radius_error, -0.1, 0.1);
  e.wheel_radius_error_std = m.number("wheel_radius_error_std", e.wheel_radius_error_std, 0, 0.05);
  e.track_width_error = m.number("track_width_error", e.track_width_error, -0.2, 0.2);
  e.track_width_error_std = m.number("track_width_error_std", e.track_width_error_std, 0, 0.05);
  e.turn_slip_per_radps = m.number("turn_slip_per_radps", e.turn_slip_per_radps, 0, 0.3);
  e.max_turn_slip = m.number("max_turn_slip", e.max_turn_slip, 0, 0.9);
}

}  // namespace robot::app
