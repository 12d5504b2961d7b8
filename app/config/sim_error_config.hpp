#pragma once
// The simulated base's systematic errors in the `sim:` section of robot and scenario files: how far
// the true wheel radii and track width sit from the nominal geometry of `base:` (which the robot's
// odometry uses), and how much the base skids on turns. On by default; `systematic_errors: false`
// gives exact kinematics (only the white slip noise is left).
#include "app/config/config_map.hpp"
#include "hal_sim/diff_drive_model.hpp"

namespace robot::app {

// Reads the keys from `sim` over `errors` (values already there are the defaults). Does not call
// finish(): the keys sit beside the other `sim:` keys.
void read_sim_errors(ConfigMap& sim, sim::DiffDriveErrors& errors);

}  // namespace robot::app
