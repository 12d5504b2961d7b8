#include "app/replay/replay_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/recording/safety_inputs_message.hpp"
#include "app/recording/stamp_consistency.hpp"

namespace robot::app {

namespace rec = robot::recording;

namespace {

// Out of all proportion to the file: replay runs the control loop through every second of the wheel
// readings' span, and robotd records them at the base I/O rate (100 Hz); a span of more than
// kMaxMeanWheelGapS per reading is no recording of the base but a wrong stamp that would only make
// the replay idle for hours. (Single wrong stamps are caught first, by StampConsistency.)
constexpr double kMaxMeanWheelGapS = 1.0;

// The header stamps replay runs on must agree with their log times (see stamp_consistency.hpp).
std::string check_stamps(const std::string& path, const char* topic, const rec::StampConsistency& c) {
  const std::vector<std::size_t> bad = c.outliers();
  if (bad.empty()) return {};
  char b[360];
  std::snprintf(b, sizeof b,
                ": implausible time: message %zu on %s is stamped %.9f s but was logged at %.9f s (the topic's messages are "
                "stamped %+.3f s from their log time); %zu such message(s): the recording is corrupt",
                bad.front() + 1, topic, static_cast<double>(c.stamp(bad.front())) * 1e-9,
                static_cast<double>(c.log_time(bad.front())) * 1e-9, c.median_offset_s(), bad.size());
  return path + b;
}

}  // namespace

std::string load_replay_log(const std::string& path, ReplayLog& log) {
  log = ReplayLog{};
  log.path = path;
  rec::McapReader reader;
  std::string err = reader.open(path);
  if (!err.empty()) return err;
  log.truncated = reader.summary().truncated;
  std::uint32_t wheel_seq = 0, imu_seq = 0;
  std::vector<double> pos, vel;
  rec::StampConsistency wheel_times, imu_times, truth_times, inputs_times;
  std::string refused;  // a message the replay cannot do without, and why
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
      wheel_times.add(stamp, m.log_time_ns);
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
      imu_times.add(s.timestamp_ns, m.log_time_ns);
      s.sequence = ++imu_seq;
      s.has_orientation = true;
      log.imu.push_back(s);
    } else if (topic == "/ground_truth/odom" && schema == "nav_msgs/msg/Odometry") {
      std::int64_t stamp = 0;
      rec::Pose3 p;
      double lin[3] = {0, 0, 0}, ang[3] = {0, 0, 0};
      if (!rec::decode_odometry(m.data, m.size, stamp, p, lin, ang)) {
        ++log.malformed;
        return true;
      }
      truth_times.add(stamp, m.log_time_ns);
      const double yaw = 2.0 * std::atan2(p.orientation_xyzw[2], p.orientation_xyzw[3]);
      log.truth.push_back({stamp, p.position[0], p.position[1], std::remainder(yaw, 2 * M_PI), lin[0], ang[2]});
    } else if (topic == "/safety/inputs") {
      // Unlike a lost wheel reading, a lost change of the safety lines changes what the loop does
      // for the rest of the replay (an e-stop press that never happened): refused, not skipped.
      rec::SafetyInputsReading r;
      if (schema != rec::kSafetyInputsSchema.name || m.channel->message_encoding != "cdr") {
        refused = path + ": /safety/inputs is " + schema + " (" + m.channel->message_encoding + "), not " +
              rec::kSafetyInputsSchema.name + " (cdr): the recording is not robotd's";
        return false;
      }
      if (!rec::decode_safety_inputs(m.data, m.size, r)) {
        refused = path + ": message " + std::to_string(inputs_times.size() + 1) +
              " on /safety/inputs does not decode: the recording is corrupt (the safety inputs would replay wrong)";
        return false;
      }
      inputs_times.add(r.stamp_ns, m.log_time_ns);
      log.inputs.push_back({r.stamp_ns, r.read_ok, r.inputs});
    } else if (schema == "sensor_msgs/msg/Image") {
      ++log.images;
    } else {
      ++log.other_messages;
    }
    return true;
  });
  if (!refused.empty()) return refused;
  if (!err.empty()) return err;
  err = check_stamps(path, "/wheels/joint_states", wheel_times);
  if (err.empty()) err = check_stamps(path, "/imu", imu_times);
  if (err.empty()) err = check_stamps(path, "/ground_truth/odom", truth_times);
  if (err.empty()) err = check_stamps(path, "/safety/inputs", inputs_times);
  if (!err.empty()) return err;
  auto by_time = [](const auto& a, const auto& b) { return a.timestamp_ns < b.timestamp_ns; };
  std::stable_sort(log.wheels.begin(), log.wheels.end(), by_time);
  std::stable_sort(log.imu.begin(), log.imu.end(), by_time);
  std::stable_sort(log.truth.begin(), log.truth.end(), by_time);
  std::stable_sort(log.inputs.begin(), log.inputs.end(), by_time);
  if (log.wheels.empty()) return path + ": no wheel readings (/wheels/joint_states) to replay";
  log.first_ns = log.wheels.front().timestamp_ns;
  log.last_ns = log.wheels.back().timestamp_ns;
  const double span_s = static_cast<double>(log.last_ns - log.first_ns) * 1e-9;
  if (span_s > kMaxMeanWheelGapS * static_cast<double>(log.wheels.size())) {
    char b[200];
    std::snprintf(b, sizeof b, ": implausible time: %zu wheel readings span %.1f s (more than %.0f s per reading)", log.wheels.size(),
                  span_s, kMaxMeanWheelGapS);
    return path + b;
  }
  return {};
}

}  // namespace robot::app
