#pragma once
// The live view for Foxglove: the Foxglove WebSocket protocol (foxglove.websocket.v1) over the
// publication layer. Every channel the recorder declares is advertised with its ros2msg schema;
// a client's subscription switches the channel on in the bus, and its messages go out as binary
// Message Data frames with the CDR payload unchanged. A client that does not keep up loses
// messages (counted per client), never the robot's time; camera channels are thinned to
// image_rate_hz per client. With teleop on, a client may publish geometry_msgs/Twist on /cmd_vel.
#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "app/bridge/foxglove/ws_transport.hpp"
#include "app/bridge/live_server.hpp"

namespace robot::bridge {

class FoxgloveServer final : public LiveServer {
 public:
  FoxgloveServer(const app::FoxgloveSettings& settings, LiveBus& bus, TeleopSink* teleop);
  ~FoxgloveServer() override;
  const char* name() const override { return "foxglove"; }
  std::string start() override;
  void stop() noexcept override;
  void write_report(app::JsonWriter& j) const override;
  std::string endpoint() const override;
  int port() const { return transport_.port(); }

  // A client further behind than this (bytes queued to its socket) loses messages.
  static constexpr std::size_t kSlowClientBytes = 4u << 20;
  // ... and one that stays that far behind this long is closed.
  static constexpr std::uint64_t kSlowClientTimeoutNs = 10'000'000'000ull;
  // Clients served at once; more are closed on arrival (each may hold kSlowClientBytes).
  static constexpr std::size_t kMaxClients = 16;

 private:
  struct Client {
    std::map<std::uint32_t, std::uint16_t> subscriptions;  // subscription id -> bus channel
    std::map<std::uint16_t, std::uint32_t> by_channel;      // bus channel -> subscription id
    std::map<std::uint16_t, std::uint64_t> last_image_ns;   // thinning of camera channels
    std::map<std::uint32_t, std::string> published;          // client channel id -> encoding (cdr|json)
    std::uint64_t dropped = 0;
    std::uint64_t behind_since_ns = 0;  // monotonic; 0: keeping up
  };

  // Server thread only.
  void on_open(ClientId c);
  void on_close(ClientId c);
  void on_text(ClientId c, const std::string& text);
  void on_binary(ClientId c, const std::uint8_t* data, std::size_t size);
  void on_tick();
  void advertise_new_channels();
  std::string advertise_json(std::size_t from) const;
  void update_wanted();
  void deliver(const RingMessage& m);
  void status(ClientId c, int level, const std::string& message);
  void teleop_message(Client& cl, ClientId c, const std::uint8_t* data, std::size_t size);

  app::FoxgloveSettings settings_;
  LiveBus& bus_;
  TeleopSink* teleop_;
  LiveConsumer& consumer_;
  WsTransport transport_;
  std::thread thread_;
  bool started_ = false;
  std::map<ClientId, Client> clients_;
  std::vector<LiveChannel> channels_;     // advertised so far
  std::vector<bool> is_image_;            // per bus channel
  std::uint64_t channels_version_ = 0;
  std::uint64_t latest_ns_ = 0, sent_time_ns_ = 0;
  std::vector<std::uint8_t> frame_;       // reused for every outgoing message
  std::uint64_t image_interval_ns_;
  std::string session_id_;

  std::atomic<std::uint64_t> clients_total_{0}, clients_max_{0}, messages_sent_{0}, bytes_sent_{0};
  std::atomic<std::uint64_t> dropped_slow_client_{0}, thinned_images_{0}, teleop_commands_{0}, teleop_rejected_{0};
  std::atomic<std::uint64_t> protocol_errors_{0}, clients_closed_slow_{0}, clients_refused_{0};
};

}  // namespace robot::bridge
