// libFuzzer target: arbitrary bytes as the recording `robot tof-odometry` loads (app/tof/tof_recording.*):
// camera info, mounts, IMU, wheels, ground truth; then truth interpolation over what was loaded.
#include <cstddef>
#include <cstdint>

#include "app/tof/tof_recording.hpp"
#include "fuzz/fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  robot::app::TofRecording rec;
  if (robot::app::load_tof_recording(robot::fuzz::input_as_file(data, size), rec).empty() && !rec.truth.empty()) {
    robot::app::TruthPose p;
    const std::int64_t a = rec.truth.front().timestamp_ns, b = rec.truth.back().timestamp_ns;
    for (int i = 0; i <= 8; ++i) robot::app::truth_at(rec.truth, a + (b - a) / 8 * i, p);
  }
  return 0;
}
