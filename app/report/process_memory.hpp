#pragma once
namespace robot::app {
// Resident set size of this process in MiB, read from /proc/self/statm without allocating.
// Returns a negative value if /proc is unavailable.
double resident_set_mb() noexcept;
}  // namespace robot::app
