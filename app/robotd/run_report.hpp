#pragma once
// DIR/report.json and DIR/trajectory.png for one robotd run.
#include <string>

#include "app/robotd/robot_system.hpp"

namespace robot::app {

// Returns an empty string on success, else what could not be written.
std::string write_run_report(const std::string& dir, const RobotSystem& sys, const RunOutcome& outcome);

// The report document alone (for tests and for printing).
std::string run_report_json(const RobotSystem& sys, const RunOutcome& outcome, const std::string& report_dir = "");

}  // namespace robot::app
