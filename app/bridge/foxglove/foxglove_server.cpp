#include "app/bridge/foxglove/foxglove_server.hpp"

#include <time.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

namespace robot::bridge {

namespace {
constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr unsigned kTickMs = 5;
constexpr std::uint8_t kOpMessageData = 0x01, kOpTime = 0x02;
constexpr std::uint8_t kClientOpMessageData = 0x01;

std::uint64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

template <typename T>
void put_le(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);  // the protocol is little-endian, as is every robot PC we build for
}

// Foxglove channel ids start at 1 (bus channel 0 is a channel too).
std::uint32_t foxglove_id(std::uint16_t bus_channel) { return static_cast<std::uint32_t>(bus_channel) + 1; }
}  // namespace

FoxgloveServer::FoxgloveServer(const app::FoxgloveSettings& settings, LiveBus& bus, TeleopSink* teleop)
    : settings_(settings),
      bus_(bus),
      teleop_(settings.teleop ? teleop : nullptr),
      consumer_(bus.add_consumer("foxglove", static_cast<std::size_t>(settings.queue_mb * 1024 * 1024))),
      transport_({[this](ClientId c) { on_open(c); }, [this](ClientId c) { on_close(c); },
                  [this](ClientId c, const std::string& t) { on_text(c, t); },
                  [this](ClientId c, const std::uint8_t* d, std::size_t n) { on_binary(c, d, n); }, [this] { on_tick(); }},
                 kSubprotocol, kTickMs),
      image_interval_ns_(static_cast<std::uint64_t>(1e9 / settings.image_rate_hz)),
      session_id_(std::to_string(now_ns())) {}

FoxgloveServer::~FoxgloveServer() { stop(); }

std::string FoxgloveServer::start() {
  const std::string err = transport_.listen(settings_.address, settings_.port);
  if (!err.empty()) return err;
  advertise_new_channels();
  thread_ = std::thread([this] { transport_.run(); });
  started_ = true;
  return {};
}

void FoxgloveServer::stop() noexcept {
  if (!started_) return;
  started_ = false;
  transport_.stop();
  if (thread_.joinable()) thread_.join();
}

std::string FoxgloveServer::advertise_json(std::size_t from) const {
  nlohmann::json chans = nlohmann::json::array();
  for (std::size_t i = from; i < channels_.size(); ++i) {
    const LiveChannel& c = channels_[i];
    chans.push_back({{"id", foxglove_id(c.id)},
                     {"topic", c.topic},
                     {"encoding", c.message_encoding},
                     {"schemaName", c.schema_name},
                     {"schema", c.schema_text},
                     {"schemaEncoding", c.schema_encoding}});
  }
  return nlohmann::json{{"op", "advertise"}, {"channels", chans}}.dump();
}

void FoxgloveServer::advertise_new_channels() {
  const std::uint64_t v = bus_.channels_version();
  if (v == channels_version_) return;
  channels_version_ = v;
  const std::size_t before = channels_.size();
  const std::vector<LiveChannel> all = bus_.channels();
  for (std::size_t i = before; i < all.size(); ++i) {
    channels_.push_back(all[i]);
    is_image_.push_back(all[i].schema_name == "sensor_msgs/msg/Image");
  }
  if (channels_.size() == before) return;
  const std::string msg = advertise_json(before);
  for (auto& [id, cl] : clients_) transport_.send_text(id, msg);
}

void FoxgloveServer::on_open(ClientId c) {
  if (clients_.size() >= kMaxClients) {
    clients_refused_.fetch_add(1, std::memory_order_relaxed);
    transport_.close(c, "too many clients");
    return;
  }
  clients_[c] = Client{};
  clients_total_.fetch_add(1, std::memory_order_relaxed);
  if (clients_.size() > clients_max_.load(std::memory_order_relaxed)) clients_max_.store(clients_.size(), std::memory_order_relaxed);
  nlohmann::json caps = nlohmann::json::array({"time"});
  nlohmann::json info = {{"op", "serverInfo"}, {"name", "robotd"}, {"metadata", nlohmann::json::object()}, {"sessionId", session_id_}};
  if (teleop_) {
    caps.push_back("clientPublish");
    info["supportedEncodings"] = {"cdr", "json"};
  }
  info["capabilities"] = caps;
  transport_.send_text(c, info.dump());
  if (!channels_.empty()) transport_.send_text(c, advertise_json(0));
}

void FoxgloveServer::on_close(ClientId c) {
  clients_.erase(c);
  update_wanted();
}

void FoxgloveServer::status(ClientId c, int level, const std::string& message) {
  if (level >= 2) protocol_errors_.fetch_add(1, std::memory_order_relaxed);
  // A client that does not read its replies gets none: its requests cannot grow its backlog.
  if (transport_.buffered_bytes(c) > kSlowClientBytes) return;
  transport_.send_text(c, nlohmann::json{{"op", "status"}, {"level", level}, {"message", message}}.dump());
}

void FoxgloveServer::update_wanted() {
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    bool wanted = false;
    for (const auto& [id, cl] : clients_) wanted |= cl.by_channel.count(static_cast<std::uint16_t>(ch)) > 0;
    consumer_.want(static_cast<std::uint16_t>(ch), wanted);
  }
}

void FoxgloveServer::on_text(ClientId c, const std::string& text) {
  auto it = clients_.find(c);
  if (it == clients_.end()) return;
  Client& cl = it->second;
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) return status(c, 2, "not a JSON object with an op");
  const std::string op = j["op"];
  try {
    if (op == "subscribe") {
      // One reply per request however many entries are wrong (the first one named).
      std::size_t bad = 0;
      std::string first;
      for (const auto& s : j.at("subscriptions")) {
        const std::uint32_t sub = s.at("id").get<std::uint32_t>();
        const std::uint32_t fid = s.at("channelId").get<std::uint32_t>();
        const auto ch = static_cast<std::uint16_t>(fid - 1);
        if (fid == 0 || fid > channels_.size()) {
          if (bad++ == 0) first = "no channel " + std::to_string(fid);
        } else if (cl.subscriptions.count(sub) || cl.by_channel.count(ch)) {
          if (bad++ == 0) first = "subscription " + std::to_string(sub) + " or channel " + std::to_string(fid) + " already in use";
        } else {
          cl.subscriptions[sub] = ch;
          cl.by_channel[ch] = sub;
        }
      }
      if (bad) status(c, 2, "subscribe: " + first + (bad > 1 ? " (and " + std::to_string(bad - 1) + " more entries refused)" : ""));
      update_wanted();
    } else if (op == "unsubscribe") {
      for (const auto& s : j.at("subscriptionIds")) {
        auto sit = cl.subscriptions.find(s.get<std::uint32_t>());
        if (sit == cl.subscriptions.end()) continue;
        cl.by_channel.erase(sit->second);
        cl.subscriptions.erase(sit);
      }
      update_wanted();
    } else if (op == "advertise") {
      if (!teleop_) return status(c, 2, "client publishing is off on this robot (network.foxglove.teleop)");
      for (const auto& ch : j.at("channels")) {
        const std::string topic = ch.at("topic"), enc = ch.at("encoding"), schema = ch.value("schemaName", "");
        if (topic != "/cmd_vel" || schema != "geometry_msgs/msg/Twist" || (enc != "cdr" && enc != "json")) {
          status(c, 2, "only /cmd_vel as geometry_msgs/msg/Twist (cdr or json) is accepted, not " + topic + " " + schema + " " + enc);
          continue;
        }
        cl.published[ch.at("id").get<std::uint32_t>()] = enc;
      }
    } else if (op == "unadvertise") {
      for (const auto& id : j.at("channelIds")) cl.published.erase(id.get<std::uint32_t>());
    } else {
      status(c, 1, "unsupported op '" + op + "'");
    }
  } catch (const std::exception& e) {
    status(c, 2, op + ": " + e.what());
  }
}

void FoxgloveServer::on_binary(ClientId c, const std::uint8_t* data, std::size_t size) {
  auto it = clients_.find(c);
  if (it == clients_.end()) return;
  if (size < 5 || data[0] != kClientOpMessageData) return status(c, 2, "unknown binary message");
  try {
    teleop_message(it->second, c, data, size);
  } catch (const std::exception& e) {
    teleop_rejected_.fetch_add(1, std::memory_order_relaxed);
    status(c, 2, std::string("/cmd_vel: ") + e.what());
  }
}

void FoxgloveServer::teleop_message(Client& cl, ClientId c, const std::uint8_t* data, std::size_t size) {
  std::uint32_t id;
  std::memcpy(&id, data + 1, 4);
  auto pit = cl.published.find(id);
  if (!teleop_ || pit == cl.published.end()) {
    teleop_rejected_.fetch_add(1, std::memory_order_relaxed);
    return status(c, 2, "message on client channel " + std::to_string(id) + ", which is not an advertised /cmd_vel");
  }
  const std::uint8_t* p = data + 5;
  const std::size_t n = size - 5;
  double v = NAN, w = NAN;
  if (pit->second == "cdr") {
    // CDR little-endian (encapsulation 00 01), then linear x y z and angular x y z as float64.
    if (n < 52 || p[0] != 0x00 || p[1] != 0x01) {
      teleop_rejected_.fetch_add(1, std::memory_order_relaxed);
      return status(c, 2, "/cmd_vel: not a little-endian CDR geometry_msgs/msg/Twist (" + std::to_string(n) + " bytes)");
    }
    std::memcpy(&v, p + 4, 8);
    std::memcpy(&w, p + 4 + 40, 8);
  } else {
    // Every field checked for its type: a client's JSON is never trusted to have the shape.
    const nlohmann::json j = nlohmann::json::parse(p, p + n, nullptr, false);
    const auto number_at = [&](const char* outer, const char* inner) {
      if (!j.is_object()) return static_cast<double>(NAN);
      const auto o = j.find(outer);
      if (o == j.end() || !o->is_object()) return static_cast<double>(NAN);
      const auto i = o->find(inner);
      return i != o->end() && i->is_number() ? i->get<double>() : static_cast<double>(NAN);
    };
    v = number_at("linear", "x");
    w = number_at("angular", "z");
  }
  if (!std::isfinite(v) || !std::isfinite(w)) {
    teleop_rejected_.fetch_add(1, std::memory_order_relaxed);
    return status(c, 2, "/cmd_vel: linear.x and angular.z must be finite numbers");
  }
  // Each client is an operator of its own (source 0 is the DDS link's).
  if (!teleop_->command(v, w, 1 + c)) {
    teleop_rejected_.fetch_add(1, std::memory_order_relaxed);
    return status(c, 1, "/cmd_vel: another operator is steering the robot");
  }
  teleop_commands_.fetch_add(1, std::memory_order_relaxed);
}

void FoxgloveServer::deliver(const RingMessage& m) {
  latest_ns_ = std::max(latest_ns_, m.log_time_ns);
  const bool image = m.channel < is_image_.size() && is_image_[m.channel];
  for (auto& [id, cl] : clients_) {
    auto sit = cl.by_channel.find(m.channel);
    if (sit == cl.by_channel.end()) continue;
    if (image) {
      std::uint64_t& last = cl.last_image_ns[m.channel];
      // A tenth of the interval of slack: frame stamps are whole nanoseconds of a period that
      // rarely divides the interval (3 x 66.666666 ms falls short of 200 ms).
      if (last != 0 && m.log_time_ns + image_interval_ns_ / 10 < last + image_interval_ns_) {
        thinned_images_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      // Keep the average at the configured rate (15 Hz thinned to 10 Hz sends two of three
      // frames, not every other one); after a gap, start afresh.
      last = last != 0 && m.log_time_ns < last + 2 * image_interval_ns_ ? last + image_interval_ns_ : m.log_time_ns;
    }
    if (transport_.buffered_bytes(id) > kSlowClientBytes) {
      ++cl.dropped;
      dropped_slow_client_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    frame_.resize(13 + m.size);
    frame_[0] = kOpMessageData;
    put_le<std::uint32_t>(frame_.data() + 1, sit->second);
    put_le<std::uint64_t>(frame_.data() + 5, m.log_time_ns);
    std::memcpy(frame_.data() + 13, m.data, m.size);
    if (transport_.send_binary(id, frame_.data(), frame_.size())) {
      messages_sent_.fetch_add(1, std::memory_order_relaxed);
      bytes_sent_.fetch_add(frame_.size(), std::memory_order_relaxed);
    }
  }
}

void FoxgloveServer::on_tick() {
  advertise_new_channels();
  RingMessage m;
  // Bounded work per tick, so a flood cannot starve the handshake and the client's messages.
  for (int n = 0; n < 4096 && consumer_.ring().peek(m); ++n) {
    deliver(m);
    consumer_.ring().pop();
  }
  const bool new_time = latest_ns_ != sent_time_ns_;
  std::uint8_t t[9];
  t[0] = kOpTime;
  put_le<std::uint64_t>(t + 1, latest_ns_);
  sent_time_ns_ = latest_ns_;
  const std::uint64_t now = now_ns();
  std::vector<ClientId> too_slow;
  for (auto& [id, cl] : clients_) {
    if (transport_.buffered_bytes(id) <= kSlowClientBytes) {
      cl.behind_since_ns = 0;
      if (new_time) transport_.send_binary(id, t, sizeof t);
      continue;
    }
    // Behind: it gets nothing more (every frame queued for it would be memory), and once it
    // has stayed behind for kSlowClientTimeoutNs it is closed.
    if (cl.behind_since_ns == 0) cl.behind_since_ns = now;
    else if (now - cl.behind_since_ns > kSlowClientTimeoutNs) too_slow.push_back(id);
  }
  for (ClientId id : too_slow) {
    clients_closed_slow_.fetch_add(1, std::memory_order_relaxed);
    transport_.close(id, "too far behind: not reading");
  }
}

std::string FoxgloveServer::endpoint() const {
  return "ws://" + settings_.address + ":" + std::to_string(transport_.port());
}

void FoxgloveServer::write_report(app::JsonWriter& j) const {
  j.value("address", settings_.address);
  j.value("port", transport_.port());
  j.value("teleop", teleop_ != nullptr);
  j.value("clients_total", clients_total_.load());
  j.value("clients_max", clients_max_.load());
  // Handed to the socket layer; what a client never read is still counted here.
  j.value("messages_queued", messages_sent_.load());
  j.value("bytes_queued", bytes_sent_.load());
  j.value("dropped_slow_client", dropped_slow_client_.load());
  j.value("clients_closed_slow", clients_closed_slow_.load());
  j.value("clients_refused", clients_refused_.load());
  j.value("dropped_queue_full", consumer_.ring().refused());
  j.value("thinned_images", thinned_images_.load());
  j.value("teleop_commands", teleop_commands_.load());
  j.value("teleop_rejected", teleop_rejected_.load());
  j.value("protocol_errors", protocol_errors_.load());
}

}  // namespace robot::bridge
