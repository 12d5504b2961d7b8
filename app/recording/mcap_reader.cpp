#include "app/recording/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "app/recording/byte_buffer.hpp"
#include "app/recording/crc32.hpp"
#include "app/recording/mcap_format.hpp"
#include "app/recording/mcap_record_layout.hpp"

namespace robot::recording {

using namespace mcap_layout;

// The chunk whose records are being parsed: its time range, and (while validating) its messages in
// order, for the message indexes that follow it.
struct McapReader::ChunkContext {
  std::uint64_t start_ns = 0, end_ns = 0;
  std::uint64_t record_offset = 0;  // of the record being parsed, within the chunk's records
  std::vector<IndexedMessage> messages;
};

McapReader::~McapReader() {
  if (data_ && mapped_) munmap(const_cast<std::uint8_t*>(data_), size_);
}

std::string McapReader::open(const std::string& path) {
  path_ = path;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return error_ = path + ": cannot open: " + std::strerror(errno);
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    ::close(fd);
    return error_ = path + ": cannot stat: " + std::strerror(errno);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return error_ = path + (S_ISDIR(st.st_mode) ? ": is a directory, not an MCAP file" : ": not a regular file");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  summary_.bytes = size_;
  if (size_ < 8 + kRecordHeader) {
    ::close(fd);
    return error_ = path + ": not an MCAP file (too short: " + std::to_string(size_) + " bytes)";
  }
  void* m = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (m == MAP_FAILED) return error_ = path + ": cannot map: " + std::strerror(errno);
  data_ = static_cast<const std::uint8_t*>(m);
  mapped_ = true;
  return error_ = validate();
}

std::string McapReader::open_memory(const std::uint8_t* data, std::size_t size, const std::string& name) {
  path_ = name;
  data_ = data;
  size_ = size;
  summary_.bytes = size_;
  if (data == nullptr || size_ < 8 + kRecordHeader)
    return error_ = name + ": not an MCAP file (too short: " + std::to_string(size_) + " bytes)";
  return error_ = validate();
}

std::string McapReader::read(const Visit& visit) {
  if (!error_.empty()) return error_;
  if (!data_) return path_ + ": not open";
  return scan(&visit);
}

std::string McapReader::validate() {
  if (std::memcmp(data_, kMcapMagic, sizeof kMcapMagic) != 0) return path_ + ": not an MCAP file (bad magic)";
  // The spec puts a header record right after the magic; without one this is no MCAP file, whatever
  // follows (random bytes behind a copied magic, say).
  {
    std::uint64_t len = 0;
    std::memcpy(&len, data_ + 9, 8);
    std::string profile, library;
    const bool fits = len <= size_ - 8 - kRecordHeader;
    ByteReader h(data_ + 8 + kRecordHeader, fits ? len : 0);
    if (data_[8] != static_cast<std::uint8_t>(Op::Header) || !fits || !h.str(profile) || !h.str(library))
      return path_ + ": not an MCAP file (no valid header record after the magic)";
    header_end_ = 8 + kRecordHeader + len;
  }
  std::string e = check_footer();
  if (!e.empty()) return e;
  e = scan(nullptr);
  if (!e.empty()) return e;
  e = check_summary();
  if (!e.empty()) return e;
  summary_.crcs_present = summary_.crcs_verified > 0;
  summary_.crcs_checked = summary_.crcs_verified > 0 && summary_.crcs_zero == 0;
  return {};
}

std::string McapReader::check_footer() {
  // A complete file ends with footer + magic; anything else was cut off.
  data_end_ = size_;
  summary_.truncated = true;
  if (size_ < header_end_ + kFooterRecord + 8 || std::memcmp(data_ + size_ - 8, kMcapMagic, 8) != 0) return {};
  footer_pos_ = size_ - 8 - kFooterRecord;
  ByteReader f(data_ + footer_pos_, kFooterRecord);
  std::uint8_t op = 0;
  std::uint64_t len = 0;
  std::uint32_t crc = 0;
  f.get(op);
  f.get(len);
  f.get(summary_start_);
  f.get(summary_offset_start_);
  f.get(crc);
  const std::string where = " (footer at byte " + std::to_string(footer_pos_) + ")";
  if (op != static_cast<std::uint8_t>(Op::Footer) || len != kFooterRecord - kRecordHeader)
    return path_ + ": ends with the MCAP magic but has no valid footer record before it" + where;
  if (summary_start_ != 0 && (summary_start_ < header_end_ || summary_start_ > footer_pos_))
    return path_ + ": footer points its summary at byte " + std::to_string(summary_start_) + ", outside the file's records (" +
           std::to_string(header_end_) + " .. " + std::to_string(footer_pos_) + ")" + where;
  if (summary_offset_start_ != 0 &&
      (summary_start_ == 0 || summary_offset_start_ < summary_start_ || summary_offset_start_ > footer_pos_))
    return path_ + ": footer points its summary offsets at byte " + std::to_string(summary_offset_start_) +
           ", outside the summary section" + where;
  // The summary CRC covers the summary section through the footer's summary_offset_start field.
  const std::uint64_t from = summary_start_ != 0 ? summary_start_ : footer_pos_;
  count_crc(crc != 0);
  if (crc != 0 && Crc32::of(data_ + from, footer_pos_ + kRecordHeader + 16 - from) != crc)
    return path_ + ": summary CRC mismatch (the summary section is corrupt)" + where;
  summary_.truncated = false;
  data_end_ = summary_start_ != 0 ? summary_start_ : footer_pos_;
  return {};
}

std::string McapReader::scan(const Visit* visit) {
  const bool validating = visit == nullptr;
  if (validating) {
    summary_.channels.clear();
    schemas_.clear();
    chunks_.clear();
    summary_.messages = summary_.complete_chunks = summary_.indexed_messages = summary_.undecodable_records = 0;
    summary_.first_ns = UINT64_MAX;
    summary_.last_ns = 0;
  }
  have_last_chunk_ = false;
  stop_ = false;
  Crc32 data_crc;  // the data section CRC covers the file from its first byte (magic) on
  data_crc.update(data_, 8);
  std::uint64_t pos = 8, readable = pos;
  bool data_end_seen = false;
  // Where a cut-off file's trailing zeros begin (a crash can leave the tail of a file zero-filled: its
  // size grew before the data reached the disk). A record running into them that does not parse is
  // the cut, not corruption. Complete records may end in zeros too; they parse.
  std::uint64_t zero_tail = size_;
  if (summary_.truncated)
    while (zero_tail > 8 && data_[zero_tail - 1] == 0) --zero_tail;
  auto fail = [&](const std::string& what) { return path_ + ": " + what + " (record at byte " + std::to_string(pos) + ")"; };

  while (pos < data_end_ && !stop_) {
    if (data_end_ - pos < kRecordHeader) {
      if (summary_.truncated) break;  // a partial record header: the file was cut here
      return fail("record header runs past the end of the data section at byte " + std::to_string(data_end_));
    }
    const std::uint8_t op = data_[pos];
    std::uint64_t len = 0;
    std::memcpy(&len, data_ + pos + 1, 8);
    if (op == 0) {
      // Opcode 0 is no record; in the zero-filled tail of a cut-off file it is the cut.
      if (summary_.truncated && pos >= zero_tail) break;
      return fail("opcode 0x00 is no MCAP record (corrupt data, or a wrong length before it)");
    }
    if (len > data_end_ - pos - kRecordHeader) {
      if (!summary_.truncated)
        return fail(std::string(op_name(op)) + " record of " + std::to_string(len) + " bytes overruns the data section (it ends at byte " +
                    std::to_string(data_end_) + ")");
      if (!known_op(op) || len >= kMaxTornRecord)
        return fail("record " + hex_op(op) + " of " + std::to_string(len) +
                    " bytes runs past the end of the file: not a recording cut off while it was written, but corrupt");
      break;  // the last record was being written when the recording stopped
    }
    const bool data_end = op == static_cast<std::uint8_t>(Op::DataEnd);
    std::string e;
    if (data_end) {
      ByteReader r(data_ + pos + kRecordHeader, len);
      std::uint32_t crc = 0;
      if (!r.get(crc)) {
        e = "data end record too short";
      } else if (validating && crc != 0 && crc != data_crc.value()) {
        e = "data section CRC mismatch (the data section is corrupt)";
      } else if (!summary_.truncated && pos + kRecordHeader + len != data_end_) {
        e = "data end record is not at the end of the data section (byte " + std::to_string(data_end_) + ")";
      } else if (validating) {
        count_crc(crc != 0);
      }
    } else {
      e = record(op, pos, data_ + pos + kRecordHeader, len, visit, nullptr);
    }
    if (!e.empty()) {
      if (summary_.truncated && pos + kRecordHeader + len > zero_tail) break;  // a record torn by the zero-filled tail
      return fail(e);
    }
    if (data_end) {
      data_end_seen = true;
      readable = pos + kRecordHeader + len;
      break;
    }
    if (validating) data_crc.update(data_ + pos, kRecordHeader + len);
    pos += kRecordHeader + len;
    readable = pos;
  }
  if (stop_) return {};
  if (!summary_.truncated && !data_end_seen)
    return path_ + ": the data section (up to byte " + std::to_string(data_end_) + ") does not end with a data end record";
  if (validating) {
    summary_.bytes_readable = readable;
    if (summary_.messages == 0) summary_.first_ns = 0;
  }
  return {};
}

std::string McapReader::record(std::uint8_t op, std::uint64_t pos, const std::uint8_t* body, std::uint64_t len,
                               const Visit* visit, ChunkContext* chunk_ctx) {
  const bool validating = visit == nullptr;
  ByteReader r(body, len);
  switch (static_cast<Op>(op)) {
    case Op::Header:
      if (chunk_ctx || pos != 8) return "a second header record";
      return {};  // checked in validate()
    case Op::Footer:
      return "footer record inside the data section";
    case Op::Schema:
      return schema(body, len, true);
    case Op::Channel:
      return channel(body, len, true);
    case Op::Message: {
      McapMessageView m;
      std::uint16_t ch = 0;
      if (!r.get(ch) || !r.get(m.sequence) || !r.get(m.log_time_ns) || !r.get(m.publish_time_ns)) return "message record too short";
      auto it = summary_.channels.find(ch);
      if (it == summary_.channels.end()) return "message on channel " + std::to_string(ch) + " before its channel record";
      if (chunk_ctx && (m.log_time_ns < chunk_ctx->start_ns || m.log_time_ns > chunk_ctx->end_ns))
        return "message log time " + seconds(m.log_time_ns) + " lies outside its chunk's range " + seconds(chunk_ctx->start_ns) +
               " .. " + seconds(chunk_ctx->end_ns);
      m.channel = &it->second;
      m.data = r.here();
      m.size = r.left();
      if (validating) {
        McapChannelInfo& c = it->second;
        if (c.messages == 0) c.first_ns = c.last_ns = m.log_time_ns;
        c.first_ns = std::min(c.first_ns, m.log_time_ns);
        c.last_ns = std::max(c.last_ns, m.log_time_ns);
        ++c.messages;
        ++summary_.messages;
        summary_.first_ns = std::min(summary_.first_ns, m.log_time_ns);
        summary_.last_ns = std::max(summary_.last_ns, m.log_time_ns);
        if (chunk_ctx) chunk_ctx->messages.push_back({chunk_ctx->record_offset, ch, m.log_time_ns});
      } else if (!(*visit)(m)) {
        stop_ = true;
      }
      return {};
    }
    case Op::Chunk:
      if (chunk_ctx) return "chunk record inside a chunk";
      return chunk(pos, body, len, visit);
    case Op::MessageIndex:
      return message_index(body, len, validating);
    case Op::ChunkIndex: {
      ChunkIndex c;
      return parse(r, c) ? "" : "malformed chunk index record";
    }
    case Op::Attachment: {
      Attachment a;
      if (!parse(r, a)) return "malformed attachment record";
      if (validating) {
        count_crc(a.crc != 0);
        if (a.crc != 0 && Crc32::of(body, a.crc_covered) != a.crc) return "attachment CRC mismatch (the attachment is corrupt)";
      }
      return {};
    }
    case Op::AttachmentIndex: {
      AttachmentIndex a;
      return parse(r, a) ? "" : "malformed attachment index record";
    }
    case Op::Statistics: {
      Statistics s;
      return parse(r, s) ? "" : "malformed statistics record";
    }
    case Op::Metadata:
      return parse_metadata(r) ? "" : "malformed metadata record";
    case Op::MetadataIndex: {
      MetadataIndex m;
      return parse(r, m) ? "" : "malformed metadata index record";
    }
    case Op::SummaryOffset: {
      SummaryOffset s;
      return parse(r, s) ? "" : "malformed summary offset record";
    }
    case Op::DataEnd:
      return "data end record inside a chunk";
    default:
      if (validating) ++summary_.undecodable_records;  // reserved or private opcode: skipped
      return {};
  }
}

std::string McapReader::schema(const std::uint8_t* body, std::uint64_t len, bool add) {
  ByteReader r(body, len);
  Schema s;
  if (!parse(r, s)) return "malformed schema record";
  if (s.id == 0) return "schema id 0 (reserved for \"no schema\")";
  auto it = schemas_.find(s.id);
  if (it == schemas_.end()) {
    if (add) schemas_[s.id] = {s.name, s.encoding};
  } else if (it->second.name != s.name || it->second.encoding != s.encoding) {
    return "schema " + std::to_string(s.id) + " redefined ('" + it->second.name + "' before, '" + s.name + "' here)";
  }
  return {};
}

std::string McapReader::channel(const std::uint8_t* body, std::uint64_t len, bool add) {
  ByteReader r(body, len);
  Channel c;
  if (!parse(r, c)) return "malformed channel record";
  auto sit = schemas_.find(c.schema_id);
  if (c.schema_id != 0 && sit == schemas_.end())
    return "channel " + std::to_string(c.id) + " refers to schema " + std::to_string(c.schema_id) + ", not defined before it";
  auto it = summary_.channels.find(c.id);
  if (it == summary_.channels.end()) {
    if (!add) return {};
    McapChannelInfo& ci = summary_.channels[c.id];
    ci.id = c.id;
    ci.schema_id = c.schema_id;
    ci.topic = c.topic;
    ci.message_encoding = c.encoding;
    if (sit != schemas_.end()) {
      ci.schema_name = sit->second.name;
      ci.schema_encoding = sit->second.encoding;
    }
  } else if (it->second.topic != c.topic || it->second.message_encoding != c.encoding || it->second.schema_id != c.schema_id) {
    return "channel " + std::to_string(c.id) + " redefined ('" + it->second.topic + "' before, '" + c.topic + "' here)";
  }
  return {};
}

std::string McapReader::chunk(std::uint64_t pos, const std::uint8_t* body, std::uint64_t len, const Visit* visit) {
  const bool validating = visit == nullptr;
  ByteReader r(body, len);
  ChunkContext ctx;
  std::uint64_t usize = 0, rlen = 0;
  std::uint32_t crc = 0;
  std::string compression;
  if (!r.get(ctx.start_ns) || !r.get(ctx.end_ns) || !r.get(usize) || !r.get(crc) || !r.str(compression) || !r.get(rlen))
    return "malformed chunk record";
  if (rlen != r.left())
    return "chunk declares " + std::to_string(rlen) + " bytes of records but holds " + std::to_string(r.left());
  if (!compression.empty()) return "compressed chunks ('" + compression + "') are not supported";
  if (usize != rlen) return "uncompressed chunk of " + std::to_string(rlen) + " bytes declares " + std::to_string(usize) + " uncompressed";
  if (ctx.start_ns > ctx.end_ns) return "chunk's message time range is reversed";
  const std::uint8_t* recs = r.here();
  if (validating) {
    count_crc(crc != 0);
    if (crc != 0 && Crc32::of(recs, rlen) != crc) return "chunk CRC mismatch (the chunk is corrupt)";
  }
  std::uint64_t p = 0;
  while (p < rlen && !stop_) {
    auto at = [&p] { return " at chunk offset " + std::to_string(p); };
    if (rlen - p < kRecordHeader) return "partial record header" + at();
    const std::uint8_t op = recs[p];
    std::uint64_t l = 0;
    std::memcpy(&l, recs + p + 1, 8);
    if (l > rlen - p - kRecordHeader) return std::string(op_name(op)) + " record of " + std::to_string(l) + " bytes overruns its chunk" + at();
    if (op == static_cast<std::uint8_t>(Op::Schema) || op == static_cast<std::uint8_t>(Op::Channel) ||
        op == static_cast<std::uint8_t>(Op::Message)) {
      ctx.record_offset = p;
      const std::string e = record(op, pos, recs + p + kRecordHeader, l, visit, &ctx);
      if (!e.empty()) return e + at();
    } else if (known_op(op) || op == 0) {
      return std::string(op == 0 ? "opcode 0x00" : op_name(op)) + " record inside a chunk" + at();
    } else if (validating) {
      ++summary_.undecodable_records;
    }
    p += kRecordHeader + l;
  }
  if (validating) {
    chunks_.push_back({pos, kRecordHeader + len, ctx.start_ns, ctx.end_ns, rlen});
    last_chunk_messages_ = std::move(ctx.messages);
    ++summary_.complete_chunks;
  }
  have_last_chunk_ = true;
  return {};
}

std::string McapReader::message_index(const std::uint8_t* body, std::uint64_t len, bool validating) {
  ByteReader r(body, len);
  std::uint16_t ch = 0;
  ByteReader entries(nullptr, 0);
  if (!r.get(ch) || !sub(r, entries) || entries.left() % 16 != 0) return "malformed message index record";
  if (!validating || !have_last_chunk_) return {};
  // Each entry must name a message of this channel, at that offset of the chunk before, with that
  // log time: the index is a second copy of every message's time.
  while (entries.left() > 0) {
    std::uint64_t t = 0, off = 0;
    entries.get(t);
    entries.get(off);
    auto it = std::lower_bound(last_chunk_messages_.begin(), last_chunk_messages_.end(), off,
                               [](const IndexedMessage& m, std::uint64_t o) { return m.offset < o; });
    if (it == last_chunk_messages_.end() || it->offset != off || it->channel != ch)
      return "message index of channel " + std::to_string(ch) + " points at chunk offset " + std::to_string(off) +
             ", where the chunk before it has no message of that channel";
    if (it->log_time_ns != t)
      return "message at chunk offset " + std::to_string(off) + " has log time " + seconds(it->log_time_ns) +
             ", its message index says " + seconds(t);
    ++summary_.indexed_messages;
  }
  return {};
}

}  // namespace robot::recording
