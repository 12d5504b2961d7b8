#pragma once
// Field layouts of the MCAP records (mcap.dev/spec), parsed with bounds checks: shared by the data
// section scan and the summary checks of McapReader. Every parse returns false instead of reading
// past the record; nested maps and arrays are checked against their own byte length, which must in
// turn fit the record.
#include <cstdint>
#include <cstdio>
#include <string>

#include "app/recording/byte_buffer.hpp"
#include "app/recording/mcap_format.hpp"

namespace robot::recording::mcap_layout {

constexpr std::uint64_t kRecordHeader = 1 + 8;
constexpr std::uint64_t kFooterRecord = kRecordHeader + 8 + 8 + 4;
// A partial record after the last complete one is what a recording cut off while it was being
// written leaves; no writer makes a single record of a terabyte, so a longer declared length is
// garbage, not a cut.
constexpr std::uint64_t kMaxTornRecord = 1ull << 40;

inline bool known_op(std::uint8_t op) { return op >= 0x01 && op <= 0x0F; }

inline const char* op_name(std::uint8_t op) {
  switch (op) {
    case 0x01: return "header";
    case 0x02: return "footer";
    case 0x03: return "schema";
    case 0x04: return "channel";
    case 0x05: return "message";
    case 0x06: return "chunk";
    case 0x07: return "message index";
    case 0x08: return "chunk index";
    case 0x09: return "attachment";
    case 0x0A: return "attachment index";
    case 0x0B: return "statistics";
    case 0x0C: return "metadata";
    case 0x0D: return "metadata index";
    case 0x0E: return "summary offset";
    case 0x0F: return "data end";
    default: return "unknown";
  }
}

inline std::string hex_op(std::uint8_t op) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", op);
  return b;
}

inline std::string seconds(std::uint64_t ns) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9f s", static_cast<double>(ns) * 1e-9);
  return b;
}

// off..off+len inside [lo, hi], without overflow.
inline bool within(std::uint64_t off, std::uint64_t len, std::uint64_t lo, std::uint64_t hi) {
  return off >= lo && off <= hi && len <= hi - off;
}

// A uint32 byte length followed by that many bytes (maps, arrays, schema data), as a reader of its own.
inline bool sub(ByteReader& r, ByteReader& out) {
  std::uint32_t n = 0;
  if (!r.get(n) || r.left() < n) return false;
  out = ByteReader(r.here(), n);
  return r.skip(n);
}

inline bool string_map(ByteReader& r) {
  ByteReader m(nullptr, 0);
  if (!sub(r, m)) return false;
  std::string k, v;
  while (m.left() > 0)
    if (!m.str(k) || !m.str(v)) return false;
  return true;
}

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding;
};
inline bool parse(ByteReader& r, Schema& s) {
  ByteReader data(nullptr, 0);
  return r.get(s.id) && r.str(s.name) && r.str(s.encoding) && sub(r, data);
}

struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, encoding;
};
inline bool parse(ByteReader& r, Channel& c) {
  return r.get(c.id) && r.get(c.schema_id) && r.str(c.topic) && r.str(c.encoding) && string_map(r);
}

struct ChunkIndex {
  std::uint64_t start_ns = 0, end_ns = 0, offset = 0, length = 0, index_length = 0, compressed = 0, uncompressed = 0;
  std::string compression;
  ByteReader index_offsets{nullptr, 0};  // (uint16 channel, uint64 offset) pairs
};
inline bool parse(ByteReader& r, ChunkIndex& c) {
  return r.get(c.start_ns) && r.get(c.end_ns) && r.get(c.offset) && r.get(c.length) && sub(r, c.index_offsets) &&
         c.index_offsets.left() % 10 == 0 && r.get(c.index_length) && r.str(c.compression) && r.get(c.compressed) &&
         r.get(c.uncompressed);
}

struct Statistics {
  std::uint64_t messages = 0;
  std::uint16_t schemas = 0;
  std::uint32_t channels = 0, attachments = 0, metadata = 0, chunks = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  ByteReader channel_counts{nullptr, 0};  // (uint16 channel, uint64 count) pairs
};
inline bool parse(ByteReader& r, Statistics& s) {
  return r.get(s.messages) && r.get(s.schemas) && r.get(s.channels) && r.get(s.attachments) && r.get(s.metadata) &&
         r.get(s.chunks) && r.get(s.start_ns) && r.get(s.end_ns) && sub(r, s.channel_counts) && s.channel_counts.left() % 10 == 0;
}

// Attachment: its CRC covers the record from log_time through the data.
struct Attachment {
  std::uint32_t crc = 0;
  std::size_t crc_covered = 0;
};
inline bool parse(ByteReader& r, Attachment& a) {
  std::uint64_t log_time = 0, create_time = 0, n = 0;
  std::string name, media;
  if (!r.get(log_time) || !r.get(create_time) || !r.str(name) || !r.str(media) || !r.get(n) || r.left() < n || !r.skip(n))
    return false;
  a.crc_covered = r.pos();
  return r.get(a.crc);
}

struct AttachmentIndex {
  std::uint64_t offset = 0, length = 0;
};
inline bool parse(ByteReader& r, AttachmentIndex& a) {
  std::uint64_t log_time = 0, create_time = 0, data_size = 0;
  std::string name, media;
  return r.get(a.offset) && r.get(a.length) && r.get(log_time) && r.get(create_time) && r.get(data_size) && r.str(name) &&
         r.str(media);
}

struct MetadataIndex {
  std::uint64_t offset = 0, length = 0;
};
inline bool parse(ByteReader& r, MetadataIndex& m) {
  std::string name;
  return r.get(m.offset) && r.get(m.length) && r.str(name);
}

inline bool parse_metadata(ByteReader& r) {
  std::string name;
  return r.str(name) && string_map(r);
}

struct SummaryOffset {
  std::uint8_t group_op = 0;
  std::uint64_t start = 0, length = 0;
};
inline bool parse(ByteReader& r, SummaryOffset& s) { return r.get(s.group_op) && r.get(s.start) && r.get(s.length); }

}  // namespace robot::recording::mcap_layout
