#include "app/bridge/ros2/ros2_server.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/bridge/ros2/raw_cdr_type.hpp"
#include "app/recording/cdr.hpp"

namespace robot::bridge::ros2 {

namespace {

constexpr std::size_t kMiB = 1024 * 1024;
constexpr const char* kCmdVelTopic = "/cmd_vel";
constexpr const char* kTwistType = "geometry_msgs::msg::dds_::Twist_";
constexpr std::size_t kMaxBatch = 256;  // ring messages per pass, so cmd_vel is read in between

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string dds_error(const std::string& what, dds_return_t rc) { return what + ": " + dds_strretcode(rc); }

dds_qos_t* make_qos(const QosProfile& p) {
  dds_qos_t* q = dds_create_qos();
  // A reliable writer whose readers lag blocks at most 10 ms (the server thread, never a loop):
  // ROS 2's default profile keeps the DDS default of 100 ms, which would only deepen the ring.
  dds_qset_reliability(q, p.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, p.depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

bool valid_cdr_header(const std::uint8_t* d, std::size_t n) {
  // XCDR1 plain CDR, little or big endian (what ROS 2 and our recorder write).
  return n >= 4 && d[0] == 0x00 && (d[1] == 0x00 || d[1] == 0x01);
}

}  // namespace

Ros2Server::Ros2Server(const app::Ros2Settings& settings, LiveBus& bus, TeleopSink* teleop)
    : settings_(settings),
      bus_(bus),
      consumer_(bus.add_consumer("ros2", static_cast<std::size_t>(settings.queue_mb * kMiB))),
      teleop_(settings.cmd_vel ? teleop : nullptr) {
  for (const std::string& t : settings_.topics) {
    if (std::any_of(topics_.begin(), topics_.end(), [&](const auto& x) { return x->ros_topic == t; })) continue;
    auto topic = std::make_unique<Topic>();
    topic->ros_topic = t;
    topic->dds_topic = dds_topic_name(t);
    topic->problem = "not recorded in this run";
    topics_.push_back(std::move(topic));
  }
}

Ros2Server::~Ros2Server() { stop(); }

std::string Ros2Server::start() {
  if (started_) return {};
  const std::string xml = cyclone_config_xml(settings_);
  if (!xml.empty()) {
    domain_ = dds_create_domain(static_cast<dds_domainid_t>(settings_.domain_id), xml.c_str());
    if (domain_ < 0) {
      const dds_return_t rc = domain_;
      domain_ = 0;
      return dds_error("cannot create the DDS domain on interface " + settings_.interface, rc);
    }
    config_source_ = "robot file (interface " + settings_.interface + ")";
  } else {
    config_source_ = "cyclone default (CYCLONEDDS_URI)";
  }
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(settings_.domain_id), nullptr, nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    participant_ = 0;
    stop();
    return dds_error("cannot create the DDS participant", rc);
  }
  publisher_ = dds_create_publisher(participant_, nullptr, nullptr);
  std::string err;
  if (publisher_ < 0) err = dds_error("cannot create the DDS publisher", publisher_);
  if (err.empty()) err = bind_channels();
  if (err.empty() && teleop_) err = create_cmd_vel_reader();
  if (!err.empty()) {
    stop();
    return err;
  }
  started_ = true;
  stopping_.store(false);
  thread_ = std::thread([this] { run(); });
  return {};
}

std::string Ros2Server::create_cmd_vel_reader() {
  ddsi_sertype* st = make_raw_cdr_sertype(kTwistType);
  const std::string name = dds_topic_name(kCmdVelTopic);
  const dds_entity_t topic = dds_create_topic_sertype(participant_, name.c_str(), &st, nullptr, nullptr, nullptr);
  if (topic < 0) {
    ddsi_sertype_unref(st);
    return dds_error("cannot create the rt/cmd_vel topic", topic);
  }
  dds_qos_t* q = make_qos(cmd_vel_qos());
  cmd_reader_ = dds_create_reader(participant_, topic, q, nullptr);
  dds_delete_qos(q);
  if (cmd_reader_ < 0) {
    const dds_return_t rc = cmd_reader_;
    cmd_reader_ = 0;
    return dds_error("cannot create the cmd_vel reader", rc);
  }
  // The thread sleeps on this between passes, so a command is handed on when it arrives.
  waitset_ = dds_create_waitset(participant_);
  const dds_entity_t cond = dds_create_readcondition(cmd_reader_, DDS_ANY_STATE);
  dds_waitset_attach(waitset_, cond, cmd_reader_);
  return {};
}

std::string Ros2Server::bind_channels() {
  seen_version_ = bus_.channels_version();
  for (const LiveChannel& c : bus_.channels()) {
    for (auto& tp : topics_) {
      Topic& t = *tp;
      if (t.ros_topic != c.topic || t.channel >= 0) continue;
      t.channel = c.id;
      t.schema = c.schema_name;
      t.dds_type = dds_type_name(c.schema_name);
      if (c.message_encoding != "cdr" || c.schema_encoding != "ros2msg" || t.dds_type.empty()) {
        t.problem = "schema '" + c.schema_name + "' (" + c.schema_encoding + "/" + c.message_encoding + ") is not a ROS 2 message";
        continue;
      }
      t.qos = qos_for_schema(c.schema_name);
      ddsi_sertype* st = make_raw_cdr_sertype(t.dds_type);
      const dds_entity_t topic = dds_create_topic_sertype(participant_, t.dds_topic.c_str(), &st, nullptr, nullptr, nullptr);
      if (topic < 0) {
        ddsi_sertype_unref(st);
        return dds_error("cannot create DDS topic " + t.dds_topic, topic);
      }
      dds_qos_t* q = make_qos(t.qos);
      t.writer = dds_create_writer(publisher_, topic, q, nullptr);
      dds_delete_qos(q);
      if (t.writer < 0) {
        const dds_return_t rc = t.writer;
        t.writer = 0;
        return dds_error("cannot create the DDS writer of " + t.dds_topic, rc);
      }
      t.sertype = st;  // the sertype the topic uses (Cyclone may hand back an equal one it knew)
      t.problem.clear();
      if (by_channel_.size() <= c.id) by_channel_.resize(c.id + 1u, nullptr);
      by_channel_[c.id] = &t;
      consumer_.want(c.id, true);
    }
  }
  return {};
}

void Ros2Server::run() noexcept {
  while (!stopping_.load(std::memory_order_acquire)) {
    // A pipeline may declare a channel after start (late channels): bind it when it appears.
    if (bus_.channels_version() != seen_version_) {
      const std::string err = bind_channels();
      if (!err.empty()) std::fprintf(stderr, "robotd: ros2: %s\n", err.c_str());
    }
    std::size_t n = 0;
    RingMessage m;
    while (n < kMaxBatch && consumer_.ring().peek(m)) {
      publish(m);
      consumer_.ring().pop();
      ++n;
    }
    if (cmd_reader_) take_cmd_vel();
    if (n == 0) {
      if (waitset_) dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(2));
      else std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

void Ros2Server::publish(const RingMessage& m) noexcept {
  Topic* t = m.channel < by_channel_.size() ? by_channel_[m.channel] : nullptr;
  if (!t || !t->writer) return;
  if (!valid_cdr_header(m.data, m.size)) {
    t->malformed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ddsi_serdata* d = make_raw_cdr_serdata(t->sertype, m.data, m.size);
  // dds_writecdr takes the serdata's reference, written or not.
  if (!d || dds_writecdr(t->writer, d) < 0) {
    t->write_errors.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::int64_t now = steady_ns();
  if (t->sent.load(std::memory_order_relaxed) == 0) t->first_ns = now;
  t->last_ns = now;
  t->sent.fetch_add(1, std::memory_order_relaxed);
}

void Ros2Server::take_cmd_vel() noexcept {
  constexpr std::uint32_t kMax = 16;
  ddsi_serdata* buf[kMax] = {};
  dds_sample_info_t info[kMax];
  const dds_return_t n = dds_takecdr(cmd_reader_, buf, kMax, info, DDS_ANY_STATE);
  if (n <= 0) return;
  bool have = false;
  double linear = 0, angular = 0;
  for (dds_return_t i = 0; i < n; ++i) {
    if (info[i].valid_data) {
      cmd_received_.fetch_add(1, std::memory_order_relaxed);
      std::size_t size = 0;
      const std::uint8_t* p = raw_cdr_bytes(buf[i], size);
      // geometry_msgs/Twist: Vector3 linear, Vector3 angular (six float64). Little-endian CDR only:
      // every ROS 2 platform robotd meets writes it (a big-endian one is counted as malformed).
      double v[6] = {};
      bool ok = p != nullptr;
      if (ok) {
        recording::CdrReader r(p, size);
        for (double& x : v) ok = ok && r.get(x);
      }
      if (ok && std::isfinite(v[0]) && std::isfinite(v[5])) {
        have = true;
        linear = v[0];
        angular = v[5];
      } else {
        cmd_malformed_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    ddsi_serdata_unref(buf[i]);
  }
  // The newest command of this pass is the one that counts (keep-last semantics).
  if (have) {
    // Source 0: the DDS link (its publishers are not told apart); refused while a Foxglove
    // operator steers.
    if (teleop_->command(linear, angular, 0)) cmd_applied_.fetch_add(1, std::memory_order_relaxed);
    else cmd_refused_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Ros2Server::stop() noexcept {
  stopping_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (participant_) {
    for (auto& t : topics_) {
      dds_publication_matched_status_t st{};
      if (t->writer && dds_get_publication_matched_status(t->writer, &st) == DDS_RETCODE_OK) t->matched_total = st.total_count;
    }
    if (cmd_reader_) {
      dds_subscription_matched_status_t st{};
      if (dds_get_subscription_matched_status(cmd_reader_, &st) == DDS_RETCODE_OK) cmd_matched_total_ = st.total_count;
    }
    dds_delete(participant_);  // its topics, writers, reader and waitset with it
    participant_ = publisher_ = cmd_reader_ = waitset_ = 0;
    for (auto& t : topics_) t->writer = 0;
  }
  if (domain_) {
    dds_delete(domain_);
    domain_ = 0;
  }
}

std::string Ros2Server::endpoint() const {
  if (!started_) return {};
  std::string e = "ROS 2 domain " + std::to_string(settings_.domain_id);
  if (!settings_.interface.empty()) e += " (interface " + settings_.interface + ")";
  e += ":";
  for (const auto& t : topics_)
    if (t->problem.empty()) e += " " + t->dds_topic;
  if (teleop_) e += ", subscribed to rt/cmd_vel";
  return e;
}

void Ros2Server::write_report(app::JsonWriter& j) const {
  j.value("domain_id", settings_.domain_id);
  j.value("interface", settings_.interface);
  j.value("dds_config", config_source_);
  j.value("serialization", "recorded CDR written as is (dds_writecdr)");
  j.begin_object("topics");
  for (const auto& tp : topics_) {
    const Topic& t = *tp;
    j.begin_object(t.ros_topic.c_str());
    j.value("dds_topic", t.dds_topic);
    j.value("published", t.problem.empty());
    if (!t.problem.empty()) j.value("why_not", t.problem);
    j.value("schema", t.schema);
    j.value("dds_type", t.dds_type);
    j.value("qos", std::string(t.qos.name) + (t.qos.reliable ? " (reliable" : " (best_effort") + ", keep_last " +
                       std::to_string(t.qos.depth) + ")");
    const std::uint64_t sent = t.sent.load();
    j.value("sent", sent);
    j.value("rate_hz", sent > 1 && t.last_ns > t.first_ns ? static_cast<double>(sent - 1) * 1e9 / static_cast<double>(t.last_ns - t.first_ns) : 0.0);
    j.value("write_errors", t.write_errors.load());
    j.value("malformed", t.malformed.load());
    j.value("matched_readers", static_cast<std::uint64_t>(t.matched_total));
    j.end_object();
  }
  j.end_object();
  j.value("queue_bytes", static_cast<std::uint64_t>(consumer_.ring().capacity_bytes()));
  j.value("queued", consumer_.ring().pushed());
  j.value("dropped", consumer_.ring().refused());
  j.begin_object("cmd_vel");
  j.value("enabled", teleop_ != nullptr);
  j.value("dds_topic", dds_topic_name(kCmdVelTopic));
  j.value("dds_type", kTwistType);
  j.value("matched_writers", static_cast<std::uint64_t>(cmd_matched_total_));
  j.value("received", cmd_received_.load());
  j.value("applied", cmd_applied_.load());
  j.value("refused_other_operator", cmd_refused_.load());
  j.value("malformed", cmd_malformed_.load());
  j.end_object();
}

}  // namespace robot::bridge::ros2
