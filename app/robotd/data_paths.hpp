#pragma once
#include <string>

namespace robot::app {

// Finds a shipped data file (kind "config" or "scenarios"): $ROBOTD_DATA_DIR/<kind>/<name>, then
// <exe>/../share/robotd/<kind>/<name> (installed), then the source tree. Empty if none exists.
std::string find_data_file(const std::string& kind, const std::string& name);

// A scenario name: <name>.yaml among the shipped scenarios (empty if there is none). Throws
// ConfigError for anything but 1 to 64 of [A-Za-z0-9_-] (a path, `..`, a control character).
std::string resolve_scenario(const std::string& arg);

}  // namespace robot::app
