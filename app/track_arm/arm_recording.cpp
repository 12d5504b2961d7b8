#include "app/track_arm/arm_recording.hpp"

#include <algorithm>

#include "app/config/arm_model_yaml.hpp"
#include "app/config/config_error.hpp"
#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"

namespace robot::app {

namespace rec = robot::recording;

std::string load_arm_recording(const std::string& path, int arm, const std::string& model_file, ArmRecording& out) {
  out = ArmRecording{};
  rec::McapReader reader;
  if (std::string err = reader.open(path); !err.empty()) return err;
  const std::string model_topic = "/ground_truth/arms/" + std::to_string(arm) + "/model";
  const std::string joints_topic = "/ground_truth/arms/" + std::to_string(arm) + "/joints";
  std::string model_text, problem;
  for (const auto& [id, ch] : reader.summary().channels)
    if (ch.topic.rfind("/ground_truth/arms/", 0) == 0 && ch.topic.size() > 7 && ch.topic.substr(ch.topic.size() - 7) == "/joints")
      ++out.arms_recorded;
  std::string err = reader.read([&](const rec::McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    if (topic == "/camera/mono/image") {
      ++out.images;
    } else if (topic == model_topic) {
      if (!rec::decode_string(m.data, m.size, model_text)) {
        problem = path + ": " + model_topic + ": malformed message";
        return false;
      }
    } else if (topic == joints_topic) {
      ArmTruthSample s;
      std::vector<double> vel;
      if (!rec::decode_joint_state(m.data, m.size, s.t_ns, s.q_rad, vel)) {
        problem = path + ": " + joints_topic + ": malformed message";
        return false;
      }
      out.truth.push_back(std::move(s));
    }
    return true;
  });
  if (!err.empty()) return err;
  if (!problem.empty()) return problem;
  if (out.truth.empty())
    return path + ": no joint angles for arm " + std::to_string(arm) + " (" + joints_topic + "); the recording has " +
           std::to_string(out.arms_recorded) + " arm(s)" +
           (reader.summary().truncated ? " in what is left of it: the file is cut off after " +
                                             std::to_string(reader.summary().bytes_readable) + " of " + std::to_string(reader.summary().bytes) +
                                             " bytes"
                                       : "");
  std::stable_sort(out.truth.begin(), out.truth.end(), [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  try {
    if (!model_file.empty()) {
      out.model = load_arm_model(model_file);
    } else {
      if (model_text.empty()) return path + ": no model for arm " + std::to_string(arm) + " (" + model_topic + "); give --model FILE";
      out.model = arm_model_from_yaml(model_text, path + ":" + model_topic);
    }
  } catch (const ConfigError& e) {
    return e.what();
  }
  out.has_model = true;
  if (out.images == 0) return path + ": no mono camera images (/camera/mono/image) in this recording";
  for (const ArmTruthSample& s : out.truth)
    if (static_cast<int>(s.q_rad.size()) != out.model.joint_count())
      return path + ": " + joints_topic + " has " + std::to_string(s.q_rad.size()) + " joint angles, the model " +
             std::to_string(out.model.joint_count()) + " joints";
  return {};
}

std::string for_each_mono_image(const std::string& path,
                                const std::function<void(std::int64_t, const std::uint8_t*, int, int, int)>& frame) {
  rec::McapReader reader;
  if (std::string err = reader.open(path); !err.empty()) return err;
  std::string problem;
  std::string err = reader.read([&](const rec::McapMessageView& m) {
    if (m.channel->topic != "/camera/mono/image") return true;
    std::int64_t t = 0;
    std::uint32_t w = 0, h = 0, step = 0;
    std::string enc;
    const std::uint8_t* px = nullptr;
    if (!rec::decode_image(m.data, m.size, t, w, h, enc, step, px) || enc != "mono8" || step < w) {
      problem = path + ": /camera/mono/image: malformed or not mono8";
      return false;
    }
    frame(t, px, static_cast<int>(w), static_cast<int>(h), static_cast<int>(step));
    return true;
  });
  return err.empty() ? problem : err;
}

bool truth_at(const std::vector<ArmTruthSample>& truth, std::int64_t t, std::vector<double>& q) {
  if (truth.empty() || t < truth.front().t_ns || t > truth.back().t_ns) return false;
  auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const ArmTruthSample& s, std::int64_t v) { return s.t_ns < v; });
  if (it->t_ns == t || it == truth.begin()) {
    q = it->q_rad;
    return true;
  }
  const ArmTruthSample& b = *it;
  const ArmTruthSample& a = *(it - 1);
  const double f = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  q.resize(a.q_rad.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = a.q_rad[j] + f * (b.q_rad[j] - a.q_rad[j]);
  return true;
}

}  // namespace robot::app
