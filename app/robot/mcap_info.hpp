#pragma once
#include <string>

namespace robot::app {
// `robot info FILE.mcap [--json]`: channels, message counts, rates and time range; says whether the
// file was cut off and how much of it is readable, whether its CRCs were computed and checked, and
// what it could not decode (records of unknown type, messages that do not decode as their schema).
// Returns the exit code: 0, or 2 for a file that is missing, not MCAP, or corrupt.
int mcap_info(const std::string& path, bool json);
}  // namespace robot::app
