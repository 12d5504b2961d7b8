#pragma once
// The publication layer: the recorder's channels (topic names, ros2msg schemas, CDR payloads),
// offered live. The recorder thread writes every encoded message once; each server (Foxglove,
// ROS 2) is a consumer with its own bounded ring and says which channels it wants, so a message
// nobody subscribed to costs one flag test and a message a slow server cannot take is dropped and
// counted — the recorder and the loops behind it never wait for the network.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/bridge/message_ring.hpp"
#include "app/recording/message_sink.hpp"

namespace robot::bridge {

struct LiveChannel {
  std::uint16_t id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::string schema_name;       // "nav_msgs/msg/Odometry"
  std::string schema_encoding;   // "ros2msg"
  std::string schema_text;
};

class LiveConsumer {
 public:
  static constexpr std::size_t kMaxChannels = 1024;
  LiveConsumer(std::string name, std::size_t ring_bytes);
  const std::string& name() const { return name_; }
  // Any thread: whether the bus copies this channel's messages into the ring.
  void want(std::uint16_t channel, bool yes) noexcept;
  bool wants(std::uint16_t channel) const noexcept;
  MessageRing& ring() noexcept { return ring_; }
  const MessageRing& ring() const noexcept { return ring_; }

 private:
  std::string name_;
  std::unique_ptr<std::atomic<bool>[]> wanted_;
  MessageRing ring_;
};

class LiveBus final : public recording::MessageSink {
 public:
  // Start-up only, before the recorder runs: a server's queue.
  LiveConsumer& add_consumer(const std::string& name, std::size_t ring_bytes);
  // The channels declared so far (a copy: any thread).
  std::vector<LiveChannel> channels() const;
  // Bumped whenever a channel is declared, so a server can notice late ones.
  std::uint64_t channels_version() const noexcept { return version_.load(std::memory_order_acquire); }

  // MessageSink (recorder thread).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data) override;
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding) override;
  bool write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::uint8_t* data, std::size_t size) override;

  std::uint64_t offered() const noexcept { return offered_.load(std::memory_order_relaxed); }
  // Messages a consumer wanted but whose ring was full (summed over consumers).
  std::uint64_t dropped() const noexcept;
  const std::vector<std::unique_ptr<LiveConsumer>>& consumers() const { return consumers_; }

 private:
  struct Schema {
    std::string name, encoding, text;
  };
  mutable std::mutex table_mutex_;  // the channel table only; never taken by write()
  std::vector<Schema> schemas_;
  std::vector<LiveChannel> channels_;
  std::atomic<std::uint64_t> version_{0};
  std::vector<std::unique_ptr<LiveConsumer>> consumers_;
  std::atomic<std::uint64_t> offered_{0};
};

}  // namespace robot::bridge
