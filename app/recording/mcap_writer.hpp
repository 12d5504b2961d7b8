#pragma once
// Writes MCAP files: messages are grouped in uncompressed chunks (each made self-contained by
// repeating the schema and channel records it uses), each followed by its message indexes, then a
// summary (schemas, channels, statistics, chunk indexes) with summary offsets so readers can seek.
// Every finished chunk goes to the file at once, so a recording cut off by SIGKILL stays readable
// up to its last complete chunk. Not real-time: runs in the recorder's (non-RT) loop.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/recording/crc32.hpp"
#include "app/recording/message_sink.hpp"

namespace robot::recording {

class McapWriter final : public MessageSink {
 public:
  McapWriter() = default;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  ~McapWriter() override;

  // Returns an empty string or why the file cannot be written.
  std::string open(const std::string& path, const std::string& profile = "ros2", std::size_t chunk_bytes = 1 << 20);
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data) override;
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding) override;
  // False once a write has failed (disk full, ...); the error is kept in error().
  bool write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::uint8_t* data, std::size_t size) override;
  // Finishes the file (last chunk, data end, summary, footer). Returns an empty string or the error.
  std::string close();

  bool is_open() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }
  std::uint64_t message_count() const { return message_count_; }

 private:
  struct SchemaRec {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRec {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
  };
  struct ChunkIndexRec {
    std::uint64_t start_time, end_time, offset, length, index_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t size;
  };

  void put_schema(std::vector<std::uint8_t>& out, const SchemaRec& s);
  void put_channel(std::vector<std::uint8_t>& out, const ChannelRec& c);
  bool flush_chunk();
  bool emit(const std::vector<std::uint8_t>& bytes);

  int fd_ = -1;
  std::string path_, error_;
  std::size_t chunk_bytes_ = 1 << 20;
  std::uint64_t offset_ = 0;  // bytes written so far
  Crc32 data_crc_;
  std::vector<SchemaRec> schemas_;
  std::vector<ChannelRec> channels_;
  // Current chunk.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::set<std::uint16_t> chunk_schemas_, chunk_channels_;
  std::uint64_t chunk_start_ = UINT64_MAX, chunk_end_ = 0;
  // Summary.
  std::vector<ChunkIndexRec> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_time_ = UINT64_MAX, last_time_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace robot::recording
