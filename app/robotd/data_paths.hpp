#pragma once
#include <string>

namespace robot::app {

// Finds a shipped data file (kind "config" or "scenarios"): $ROBOTD_DATA_DIR/<kind>/<name>, then
// <exe>/../share/robotd/<kind>/<name> (installed), then the source tree. Empty if none exists.
std::string find_data_file(const std::string& kind, const std::string& name);

// A scenario argument: a path when it names a file, else <name>.yaml among the shipped scenarios.
std::string resolve_scenario(const std::string& arg);

}  // namespace robot::app
