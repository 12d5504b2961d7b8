#pragma once
// Where the recorder's encoded messages go: the MCAP file, the live publication layer, or both.
// Schemas and channels are declared at start-up; write() runs on the recorder's (non-RT) thread.
#include <cstddef>
#include <cstdint>
#include <string>

namespace robot::recording {

class MessageSink {
 public:
  virtual ~MessageSink() = default;
  // Ids start at 1 for schemas (0 is "no schema" in MCAP) and at 0 for channels.
  virtual std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data) = 0;
  virtual std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding) = 0;
  // False when the message could not be taken (a failed file write; a full live queue).
  virtual bool write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                     const std::uint8_t* data, std::size_t size) = 0;
};

}  // namespace robot::recording
