#pragma once
#include <string>

namespace robot::app {
// `robot info FILE.mcap [--json]`: channels, message counts, rates and time range; says whether the
// file was cut off and how much of it is readable. Returns the exit code.
int mcap_info(const std::string& path, bool json);
}  // namespace robot::app
