#include "app/replay/recording_diff.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"

namespace robot::app {

namespace rec = robot::recording;

namespace {
// A message in place, in its file's mapping (the reader stays open while the files are compared).
struct Message {
  std::uint64_t log_time_ns;
  const std::uint8_t* data;
  std::size_t size;
  bool same_bytes(const Message& o) const { return size == o.size && std::equal(data, data + size, o.data); }
};

struct Channel {
  std::string schema;
  std::vector<Message> messages;
};

struct File {
  std::vector<std::string> order;
  std::map<std::string, Channel> topics;
};

std::string load(rec::McapReader& reader, const std::string& path, File& f) {
  std::string err = reader.open(path);
  if (!err.empty()) return err;
  return reader.read([&](const rec::McapMessageView& m) {
    auto [it, added] = f.topics.try_emplace(m.channel->topic);
    if (added) {
      f.order.push_back(m.channel->topic);
      it->second.schema = m.channel->schema_name;
    }
    it->second.messages.push_back({m.log_time_ns, m.data, m.size});
    return true;
  });
}

bool planar(const std::string& schema, const Message& m, PlanarSample& s) {
  rec::Pose3 p;
  std::int64_t stamp = 0;
  const bool ok = schema == rec::kOdometrySchema.name ? rec::decode_odometry_pose(m.data, m.size, stamp, p)
                                                      : rec::decode_pose_stamped(m.data, m.size, stamp, p);
  if (!ok) return false;
  s = {stamp, p.position[0], p.position[1], 2.0 * std::atan2(p.orientation_xyzw[2], p.orientation_xyzw[3])};
  return true;
}

ChannelDiff compare(const std::string& topic, const Channel& a, const Channel& b) {
  ChannelDiff d;
  d.topic = topic;
  d.schema = a.schema;
  d.messages_a = a.messages.size();
  d.messages_b = b.messages.size();
  d.is_pose = a.schema == b.schema && (a.schema == rec::kOdometrySchema.name || a.schema == rec::kPoseStampedSchema.name);
  const std::size_t n = std::min(a.messages.size(), b.messages.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Message& ma = a.messages[i];
    const Message& mb = b.messages[i];
    if (!ma.same_bytes(mb) || ma.log_time_ns != mb.log_time_ns) {
      ++d.differing;
      if (d.first_difference < 0) {
        d.first_difference = static_cast<std::int64_t>(i);
        d.first_difference_ns = static_cast<std::int64_t>(ma.log_time_ns);
      }
    }
    PlanarSample pa, pb;
    if (d.is_pose && planar(a.schema, ma, pa) && planar(b.schema, mb, pb)) {
      d.track_a.push_back(pa);
      d.track_b.push_back(pb);
      d.max_position_difference_m = std::max(d.max_position_difference_m, std::hypot(pa.x_m - pb.x_m, pa.y_m - pb.y_m));
      d.max_yaw_difference_rad = std::max(d.max_yaw_difference_rad, std::abs(std::remainder(pa.yaw_rad - pb.yaw_rad, 2 * M_PI)));
    }
  }
  if (d.first_difference < 0 && a.messages.size() != b.messages.size()) {
    d.first_difference = static_cast<std::int64_t>(n);
    const auto& longer = a.messages.size() > n ? a.messages : b.messages;
    d.first_difference_ns = static_cast<std::int64_t>(longer[n].log_time_ns);
  }
  return d;
}
}  // namespace

bool RecordingDiff::identical() const {
  if (!only_in_a.empty() || !only_in_b.empty()) return false;
  return std::all_of(common.begin(), common.end(), [](const ChannelDiff& c) { return c.identical(); });
}

std::string diff_recordings(const std::string& a, const std::string& b, RecordingDiff& out) {
  out = {};
  rec::McapReader ra, rb;
  File fa, fb;
  std::string err = load(ra, a, fa);
  if (err.empty()) err = load(rb, b, fb);
  if (!err.empty()) return err;
  for (const std::string& t : fa.order) {
    const auto it = fb.topics.find(t);
    if (it == fb.topics.end()) out.only_in_a.push_back(t);
    else out.common.push_back(compare(t, fa.topics.at(t), it->second));
  }
  for (const std::string& t : fb.order)
    if (!fa.topics.count(t)) out.only_in_b.push_back(t);
  return {};
}

}  // namespace robot::app
