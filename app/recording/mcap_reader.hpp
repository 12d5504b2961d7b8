#pragma once
// Reads MCAP files written by McapWriter (and any uncompressed MCAP): validates magic, footer and
// CRCs, and visits every message in file order. A file without a valid footer (cut off while
// recording) is read record by record up to its last complete chunk and reported as truncated.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace robot::recording {

struct McapChannelInfo {
  std::uint16_t id = 0;
  std::string topic, message_encoding, schema_name, schema_encoding;
  std::uint64_t messages = 0;
  std::uint64_t first_ns = 0, last_ns = 0;
};

struct McapMessageView {
  const McapChannelInfo* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct McapSummary {
  bool truncated = false;           // no valid footer: read up to the last complete chunk
  std::uint64_t complete_chunks = 0;
  std::uint64_t messages = 0;
  std::uint64_t first_ns = 0, last_ns = 0;
  std::uint64_t bytes = 0, bytes_readable = 0;
  bool crcs_checked = false;        // chunk, data and summary CRCs verified where present
  std::map<std::uint16_t, McapChannelInfo> channels;
};

class McapReader {
 public:
  // Maps the file. Returns an empty string or what is wrong with it (which file and why).
  std::string open(const std::string& path);
  // Calls `visit` for every message in file order; stops early if it returns false.
  // Returns an empty string or the corruption found.
  std::string read(const std::function<bool(const McapMessageView&)>& visit);
  const McapSummary& summary() const { return summary_; }
  ~McapReader();

 private:
  std::string scan(const std::function<bool(const McapMessageView&)>* visit);
  std::string path_;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::uint64_t data_end_ = 0;  // where the data section's records end
  McapSummary summary_;
  struct SchemaInfo {
    std::string name, encoding;
  };
  std::map<std::uint16_t, SchemaInfo> schemas_;
};

}  // namespace robot::recording
