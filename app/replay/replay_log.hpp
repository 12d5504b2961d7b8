#pragma once
// A recording loaded for replay: the recorded sensor samples decoded back into HAL types, in time
// order, and the recorded ground truth. (Replay lives in app/, beside the MCAP reader it uses,
// rather than in hal_sim/, which must not depend on app/.)
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/hal/digital_inputs.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::app {

struct TruthPose {
  std::int64_t timestamp_ns = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double linear_mps = 0, angular_radps = 0;  // the recorded twist (base_link)
};

// A change of the safety inputs, as the control loop read it.
struct RecordedInputs {
  std::int64_t timestamp_ns = 0;
  bool read_ok = false;
  hal::DigitalInputs inputs;
};

struct ReplayLog {
  std::string path;
  std::vector<hal::WheelState> wheels;
  std::vector<hal::ImuSample> imu;
  std::vector<TruthPose> truth;  // /ground_truth/odom, if recorded
  std::vector<RecordedInputs> inputs;  // /safety/inputs, if recorded (changes only)
  std::uint64_t images = 0, other_messages = 0, malformed = 0;
  bool truncated = false;
  std::int64_t first_ns = 0, last_ns = 0;
};

// Loads FILE.mcap. Returns an empty string or what is wrong with the file (it names the file).
std::string load_replay_log(const std::string& path, ReplayLog& log);

}  // namespace robot::app
