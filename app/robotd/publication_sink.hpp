#pragma once
// What the recorder writes to: the MCAP file (with --record), the live publication layer (with a
// network server on), or both. The file decides what counts as a write error; the live side drops
// what its consumers cannot take and counts it there.
#include <cstdint>
#include <string>
#include <vector>

#include "app/bridge/live_bus.hpp"
#include "app/recording/mcap_writer.hpp"

namespace robot::app {

class PublicationSink final : public recording::MessageSink {
 public:
  PublicationSink(recording::McapWriter* file, bridge::LiveBus* live) : file_(file), live_(live) {}

  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data) override {
    file_schema_.push_back(file_ ? file_->add_schema(name, encoding, data) : 0);
    live_schema_.push_back(live_ ? live_->add_schema(name, encoding, data) : 0);
    return static_cast<std::uint16_t>(file_schema_.size());
  }
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& enc) override {
    const std::size_t s = schema_id - 1u;
    file_channel_.push_back(file_ ? file_->add_channel(file_schema_.at(s), topic, enc) : 0);
    live_channel_.push_back(live_ ? live_->add_channel(live_schema_.at(s), topic, enc) : 0);
    return static_cast<std::uint16_t>(file_channel_.size() - 1);
  }
  bool write(std::uint16_t ch, std::uint32_t seq, std::uint64_t log_ns, std::uint64_t pub_ns, const std::uint8_t* data,
             std::size_t size) override {
    ++messages_;
    if (live_) live_->write(live_channel_[ch], seq, log_ns, pub_ns, data, size);
    return file_ ? file_->write(file_channel_[ch], seq, log_ns, pub_ns, data, size) : true;
  }

  bool records() const { return file_ != nullptr; }
  // Messages written to the file (with one), else offered to the live layer.
  std::uint64_t message_count() const { return file_ ? file_->message_count() : messages_; }
  std::string close() { return file_ ? file_->close() : std::string(); }

 private:
  recording::McapWriter* file_;
  bridge::LiveBus* live_;
  std::vector<std::uint16_t> file_schema_, live_schema_, file_channel_, live_channel_;
  std::uint64_t messages_ = 0;
};

}  // namespace robot::app
