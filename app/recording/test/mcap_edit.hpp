#pragma once
// Test helpers that damage MCAP files on purpose: find the records and messages of a file written by
// McapWriter, zero its CRCs ("not computed", as MCAP allows), patch fields. Header-only, for the
// reader's unit tests and the tool-level tests in tests/integration/.
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace robot::recording::test {

struct RecordAt {
  std::size_t pos = 0;  // of the opcode
  std::uint8_t op = 0;
  std::uint64_t len = 0;
};

template <typename T>
T get_at(const std::string& b, std::size_t at) {
  if (at + sizeof(T) > b.size()) throw std::out_of_range("mcap_edit: read past the end");
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}
template <typename T>
void put_at(std::string& b, std::size_t at, T v) {
  if (at + sizeof(T) > b.size()) throw std::out_of_range("mcap_edit: write past the end");
  std::memcpy(b.data() + at, &v, sizeof(T));
}

inline std::vector<RecordAt> records(const std::string& b, std::size_t from, std::size_t to) {
  std::vector<RecordAt> out;
  std::size_t p = from;
  while (p + 9 <= to) {
    RecordAt r{p, static_cast<std::uint8_t>(b[p]), get_at<std::uint64_t>(b, p + 1)};
    if (r.len > to - p - 9) break;
    out.push_back(r);
    p += 9 + r.len;
  }
  return out;
}

struct Layout {
  std::size_t footer = 0;
  std::uint64_t summary_start = 0;
  std::vector<RecordAt> data;  // the data section's records
};

// The layout of a complete file (footer + magic at the end).
inline Layout layout(const std::string& b) {
  Layout l;
  if (b.size() < 8 + 29 + 8 || b[b.size() - 8 - 29] != 0x02) throw std::runtime_error("mcap_edit: no footer");
  l.footer = b.size() - 8 - 29;
  l.summary_start = get_at<std::uint64_t>(b, l.footer + 9);
  l.data = records(b, 8, l.summary_start ? l.summary_start : l.footer);
  return l;
}

// Chunk body: start(8) end(8) uncompressed_size(8) crc(4) compression(4 + n) records_length(8) records.
inline std::size_t chunk_records_at(const std::string& b, const RecordAt& chunk) {
  const std::size_t body = chunk.pos + 9;
  return body + 28 + 4 + get_at<std::uint32_t>(b, body + 28) + 8;
}

// All CRCs of a file written by McapWriter to 0: chunks, data end, summary.
inline void zero_crcs(std::string& b) {
  const Layout l = layout(b);
  for (const RecordAt& r : l.data) {
    if (r.op == 0x06) put_at<std::uint32_t>(b, r.pos + 9 + 24, 0);
    if (r.op == 0x0F) put_at<std::uint32_t>(b, r.pos + 9, 0);
  }
  put_at<std::uint32_t>(b, l.footer + 25, 0);
}

struct MessageAt {
  std::size_t pos = 0;  // of the message record's opcode
  std::uint16_t channel = 0;
  std::string topic;
  std::uint32_t sequence = 0;
  std::size_t data = 0, size = 0;  // the payload (CDR)
  std::size_t chunk_pos = 0;       // of the chunk it sits in
};

// Every message inside the file's chunks, with its topic.
inline std::vector<MessageAt> messages(const std::string& b) {
  std::vector<MessageAt> out;
  std::map<std::uint16_t, std::string> topics;
  for (const RecordAt& c : layout(b).data) {
    if (c.op != 0x06) continue;
    const std::size_t recs = chunk_records_at(b, c);
    for (const RecordAt& r : records(b, recs, c.pos + 9 + c.len)) {
      if (r.op == 0x04) topics[get_at<std::uint16_t>(b, r.pos + 9)] = b.substr(r.pos + 9 + 8, get_at<std::uint32_t>(b, r.pos + 9 + 4));
      if (r.op != 0x05) continue;
      MessageAt m;
      m.pos = r.pos;
      m.channel = get_at<std::uint16_t>(b, r.pos + 9);
      m.topic = topics[m.channel];
      m.sequence = get_at<std::uint32_t>(b, r.pos + 11);
      m.data = r.pos + 9 + 22;
      m.size = r.len - 22;
      m.chunk_pos = c.pos;
      out.push_back(m);
    }
  }
  return out;
}

inline const MessageAt& find_message(const std::vector<MessageAt>& all, const std::string& topic, std::uint32_t sequence) {
  for (const MessageAt& m : all)
    if (m.topic == topic && m.sequence == sequence) return m;
  throw std::runtime_error("mcap_edit: no message " + std::to_string(sequence) + " on " + topic);
}

}  // namespace robot::recording::test
