#pragma once
// A small MCAP recording written message by message for the replay tests: channels by schema and
// topic, each message encoded into buf() and put at its stamp (log time = stamp).
#include <cstdint>
#include <string>
#include <vector>

#include "app/recording/mcap_writer.hpp"
#include "app/recording/ros_messages.hpp"

namespace robot::test {

class TestRecording {
 public:
  std::string open(const std::string& path) { return writer_.open(path); }
  std::uint16_t channel(const recording::RosSchema& s, const char* topic) {
    return writer_.add_channel(writer_.add_schema(s.name, "ros2msg", s.text), topic, "cdr");
  }
  std::vector<std::uint8_t>& buf() { return buf_; }
  // Writes what buf() holds on `channel` at `stamp_ns`.
  void put(std::uint16_t channel, std::int64_t stamp_ns) {
    const auto t = static_cast<std::uint64_t>(stamp_ns);
    writer_.write(channel, ++seq_, t, t, buf_.data(), buf_.size());
  }
  // The two wheels' joint state at `stamp_ns` (positions in rad, velocities in rad/s).
  void put_wheels(std::uint16_t channel, std::int64_t stamp_ns, double position_rad, double velocity_radps) {
    const double pos[2] = {position_rad, position_rad}, vel[2] = {velocity_radps, velocity_radps};
    recording::encode_joint_state(buf_, stamp_ns, wheel_names_, pos, vel, 2);
    put(channel, stamp_ns);
  }
  std::string close() { return writer_.close(); }

 private:
  recording::McapWriter writer_;
  std::vector<std::uint8_t> buf_;
  std::uint32_t seq_ = 0;
  std::vector<std::string> wheel_names_ = {"left_wheel_joint", "right_wheel_joint"};
};

}  // namespace robot::test
