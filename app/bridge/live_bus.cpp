#include "app/bridge/live_bus.hpp"

namespace robot::bridge {

LiveConsumer::LiveConsumer(std::string name, std::size_t ring_bytes)
    : name_(std::move(name)), wanted_(new std::atomic<bool>[kMaxChannels]), ring_(ring_bytes) {
  for (std::size_t i = 0; i < kMaxChannels; ++i) wanted_[i].store(false, std::memory_order_relaxed);
}

void LiveConsumer::want(std::uint16_t channel, bool yes) noexcept {
  if (channel < kMaxChannels) wanted_[channel].store(yes, std::memory_order_relaxed);
}

bool LiveConsumer::wants(std::uint16_t channel) const noexcept {
  return channel < kMaxChannels && wanted_[channel].load(std::memory_order_relaxed);
}

LiveConsumer& LiveBus::add_consumer(const std::string& name, std::size_t ring_bytes) {
  consumers_.push_back(std::make_unique<LiveConsumer>(name, ring_bytes));
  return *consumers_.back();
}

std::vector<LiveChannel> LiveBus::channels() const {
  std::lock_guard<std::mutex> lock(table_mutex_);
  return channels_;
}

std::uint16_t LiveBus::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  std::lock_guard<std::mutex> lock(table_mutex_);
  schemas_.push_back({name, encoding, data});
  return static_cast<std::uint16_t>(schemas_.size());  // 1-based, as in MCAP
}

std::uint16_t LiveBus::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding) {
  std::lock_guard<std::mutex> lock(table_mutex_);
  LiveChannel c;
  c.id = static_cast<std::uint16_t>(channels_.size());
  c.topic = topic;
  c.message_encoding = message_encoding;
  if (schema_id >= 1 && schema_id <= schemas_.size()) {
    const Schema& s = schemas_[schema_id - 1];
    c.schema_name = s.name;
    c.schema_encoding = s.encoding;
    c.schema_text = s.text;
  }
  channels_.push_back(c);
  version_.fetch_add(1, std::memory_order_release);
  return c.id;
}

bool LiveBus::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t,
                    const std::uint8_t* data, std::size_t size) {
  offered_.fetch_add(1, std::memory_order_relaxed);
  bool all = true;
  for (const auto& c : consumers_)
    if (c->wants(channel_id) && !c->ring().try_push(channel_id, sequence, log_time_ns, data, size)) all = false;
  return all;
}

std::uint64_t LiveBus::dropped() const noexcept {
  std::uint64_t n = 0;
  for (const auto& c : consumers_) n += c->ring().refused();
  return n;
}

}  // namespace robot::bridge
