#include "app/replay/replay_log.hpp"

#include <algorithm>
#include <cmath>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"

namespace robot::app {

namespace rec = robot::recording;

std::string load_replay_log(const std::string& path, ReplayLog& log) {
  log = ReplayLog{};
  log.path = path;
  rec::McapReader reader;
  std::string err = reader.open(path);
  if (!err.empty()) return err;
  log.truncated = reader.summary().truncated;
  std::uint32_t wheel_seq = 0, imu_seq = 0;
  std::vector<double> pos, vel;
  err = reader.read([&](const rec::McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    const std::string& schema = m.channel->schema_name;
    if (topic == "/wheels/joint_states" && schema == "sensor_msgs/msg/JointState") {
      hal::WheelState ws;
      std::int64_t stamp = 0;
      if (!rec::decode_joint_state(m.data, m.size, stamp, pos, vel) || pos.size() < 2) {
        ++log.malformed;
        return true;
      }
      ws.timestamp_ns = stamp;
      ws.sequence = ++wheel_seq;
      for (int i = 0; i < 2; ++i) {
        ws.position_rad[i] = pos[static_cast<std::size_t>(i)];
        ws.velocity_radps[i] = vel.size() >= 2 ? vel[static_cast<std::size_t>(i)] : 0.0;
      }
      log.wheels.push_back(ws);
    } else if (topic == "/imu" && schema == "sensor_msgs/msg/Imu") {
      hal::ImuSample s;
      if (!rec::decode_imu(m.data, m.size, s)) {
        ++log.malformed;
        return true;
      }
      s.sequence = ++imu_seq;
      s.has_orientation = true;
      log.imu.push_back(s);
    } else if (topic == "/ground_truth/odom" && schema == "nav_msgs/msg/Odometry") {
      std::int64_t stamp = 0;
      rec::Pose3 p;
      if (!rec::decode_odometry_pose(m.data, m.size, stamp, p)) {
        ++log.malformed;
        return true;
      }
      const double yaw = 2.0 * std::atan2(p.orientation_xyzw[2], p.orientation_xyzw[3]);
      log.truth.push_back({stamp, p.position[0], p.position[1], std::remainder(yaw, 2 * M_PI)});
    } else if (schema == "sensor_msgs/msg/Image") {
      ++log.images;
    } else {
      ++log.other_messages;
    }
    return true;
  });
  if (!err.empty()) return err;
  auto by_time = [](const auto& a, const auto& b) { return a.timestamp_ns < b.timestamp_ns; };
  std::stable_sort(log.wheels.begin(), log.wheels.end(), by_time);
  std::stable_sort(log.imu.begin(), log.imu.end(), by_time);
  std::stable_sort(log.truth.begin(), log.truth.end(), by_time);
  if (log.wheels.empty()) return path + ": no wheel readings (/wheels/joint_states) to replay";
  log.first_ns = log.wheels.front().timestamp_ns;
  log.last_ns = log.wheels.back().timestamp_ns;
  return {};
}

}  // namespace robot::app
