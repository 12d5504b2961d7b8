// McapReader, second half: the summary section and the summary offsets, checked against the data
// section scanned before (the summary repeats what the data holds, so any disagreement is corruption).
#include <algorithm>
#include <cstring>

#include "app/recording/byte_buffer.hpp"
#include "app/recording/mcap_format.hpp"
#include "app/recording/mcap_reader.hpp"
#include "app/recording/mcap_record_layout.hpp"

namespace robot::recording {

using namespace mcap_layout;

std::string McapReader::check_summary() {
  if (summary_.truncated || summary_start_ == 0) return {};
  const std::uint64_t summary_end = summary_offset_start_ != 0 ? summary_offset_start_ : footer_pos_;
  // Both sections are runs of whole records that end exactly where the next section begins.
  auto walk = [&](std::uint64_t from, std::uint64_t to, bool offsets) -> std::string {
    std::uint64_t pos = from;
    while (pos < to) {
      auto at = [&pos] { return " (record at byte " + std::to_string(pos) + ")"; };
      if (to - pos < kRecordHeader) return path_ + ": partial record header in the summary" + at();
      const std::uint8_t op = data_[pos];
      std::uint64_t len = 0;
      std::memcpy(&len, data_ + pos + 1, 8);
      if (len > to - pos - kRecordHeader)
        return path_ + ": " + op_name(op) + " record of " + std::to_string(len) + " bytes overruns the summary" +
               (offsets ? " offset section" : " section") + at();
      std::string e;
      if (offsets) {
        if (op == static_cast<std::uint8_t>(Op::SummaryOffset)) {
          ByteReader r(data_ + pos + kRecordHeader, len);
          SummaryOffset s;
          if (!parse(r, s)) e = "malformed summary offset record";
          else if (!within(s.start, s.length, summary_start_, summary_end))
            e = "summary offset points at bytes outside the summary section";
          else if (s.length < kRecordHeader || data_[s.start] != s.group_op)
            e = "summary offset for " + std::string(op_name(s.group_op)) + " records points at a " + op_name(data_[s.start]) + " record";
        } else if (known_op(op) || op == 0) {
          e = std::string(op_name(op)) + " record in the summary offset section";
        } else {
          ++summary_.undecodable_records;
        }
      } else {
        e = summary_record(op, pos, data_ + pos + kRecordHeader, len);
      }
      if (!e.empty()) return path_ + ": " + e + at();
      pos += kRecordHeader + len;
    }
    return {};
  };
  std::string e = walk(summary_start_, summary_end, false);
  if (e.empty() && summary_offset_start_ != 0) e = walk(summary_offset_start_, footer_pos_, true);
  return e;
}

std::string McapReader::summary_record(std::uint8_t op, std::uint64_t, const std::uint8_t* body, std::uint64_t len) {
  ByteReader r(body, len);
  switch (static_cast<Op>(op)) {
    case Op::Schema: {  // a schema only the summary names (no message used it) is still one channels may refer to
      const std::string e = schema(body, len, true);
      return e.empty() ? e : "summary: " + e;
    }
    case Op::Channel: {
      const std::string e = channel(body, len, false);
      return e.empty() ? e : "summary: " + e;
    }
    case Op::Statistics:
      return statistics(body, len);
    case Op::ChunkIndex:
      return chunk_index(body, len);
    case Op::AttachmentIndex: {
      AttachmentIndex a;
      if (!parse(r, a)) return "malformed attachment index record";
      return points_at(a.offset, a.length, static_cast<std::uint8_t>(Op::Attachment), "attachment index");
    }
    case Op::MetadataIndex: {
      MetadataIndex m;
      if (!parse(r, m)) return "malformed metadata index record";
      return points_at(m.offset, m.length, static_cast<std::uint8_t>(Op::Metadata), "metadata index");
    }
    case Op::Metadata:
      return parse_metadata(r) ? "" : "malformed metadata record";
    default:
      if (known_op(op) || op == 0) return std::string(op == 0 ? "opcode 0x00" : op_name(op)) + " record in the summary section";
      ++summary_.undecodable_records;
      return {};
  }
}

// offset..offset+length must be a record of opcode `op` inside the data section.
std::string McapReader::points_at(std::uint64_t offset, std::uint64_t length, std::uint8_t op, const char* what) const {
  if (!within(offset, length, 8, data_end_) || length < kRecordHeader)
    return std::string(what) + " points at bytes " + std::to_string(offset) + " + " + std::to_string(length) +
           ", outside the data section";
  if (data_[offset] != op)
    return std::string(what) + " points at byte " + std::to_string(offset) + ", which holds a " + op_name(data_[offset]) + " record";
  return {};
}

std::string McapReader::statistics(const std::uint8_t* body, std::uint64_t len) {
  ByteReader r(body, len);
  Statistics s;
  if (!parse(r, s)) return "malformed statistics record";
  const McapSummary& m = summary_;
  if (s.messages != m.messages)
    return "summary statistics count " + std::to_string(s.messages) + " messages, the data section holds " + std::to_string(m.messages);
  if (m.messages > 0 && (s.start_ns != m.first_ns || s.end_ns != m.last_ns))
    return "summary statistics give the messages' times as " + seconds(s.start_ns) + " .. " + seconds(s.end_ns) +
           ", the data section's messages span " + seconds(m.first_ns) + " .. " + seconds(m.last_ns);
  if (s.chunks != m.complete_chunks)
    return "summary statistics count " + std::to_string(s.chunks) + " chunks, the data section holds " + std::to_string(m.complete_chunks);
  while (s.channel_counts.left() > 0) {
    std::uint16_t ch = 0;
    std::uint64_t n = 0;
    s.channel_counts.get(ch);
    s.channel_counts.get(n);
    auto it = m.channels.find(ch);
    const std::uint64_t have = it == m.channels.end() ? 0 : it->second.messages;
    if (n != have)
      return "summary statistics count " + std::to_string(n) + " messages on channel " + std::to_string(ch) + ", the data section holds " +
             std::to_string(have);
  }
  summary_.statistics_checked = true;
  return {};
}

std::string McapReader::chunk_index(const std::uint8_t* body, std::uint64_t len) {
  ByteReader r(body, len);
  ChunkIndex ci;
  if (!parse(r, ci)) return "malformed chunk index record";
  auto it = std::lower_bound(chunks_.begin(), chunks_.end(), ci.offset, [](const ChunkSeen& c, std::uint64_t o) { return c.offset < o; });
  if (it == chunks_.end() || it->offset != ci.offset || it->length != ci.length)
    return "chunk index names a chunk at byte " + std::to_string(ci.offset) + " of " + std::to_string(ci.length) +
           " bytes; the data section has none there";
  if (it->start_ns != ci.start_ns || it->end_ns != ci.end_ns)
    return "chunk index gives the chunk at byte " + std::to_string(ci.offset) + " the times " + seconds(ci.start_ns) + " .. " +
           seconds(ci.end_ns) + ", the chunk says " + seconds(it->start_ns) + " .. " + seconds(it->end_ns);
  if (!ci.compression.empty() || ci.compressed != it->records_length || ci.uncompressed != it->records_length)
    return "chunk index disagrees with the chunk at byte " + std::to_string(ci.offset) + " on its compression or size";
  if (!within(ci.offset + ci.length, ci.index_length, 8, data_end_))
    return "chunk index: the message indexes of the chunk at byte " + std::to_string(ci.offset) + " run past the data section";
  while (ci.index_offsets.left() > 0) {
    std::uint16_t ch = 0;
    std::uint64_t off = 0;
    ci.index_offsets.get(ch);
    ci.index_offsets.get(off);
    std::string e = points_at(off, kRecordHeader + 2, static_cast<std::uint8_t>(Op::MessageIndex), "chunk index's message index offset");
    if (!e.empty()) return e;
    std::uint16_t at_ch = 0;
    std::memcpy(&at_ch, data_ + off + kRecordHeader, 2);
    if (at_ch != ch)
      return "chunk index points channel " + std::to_string(ch) + "'s message index at byte " + std::to_string(off) +
             ", which indexes channel " + std::to_string(at_ch);
  }
  return {};
}

}  // namespace robot::recording
