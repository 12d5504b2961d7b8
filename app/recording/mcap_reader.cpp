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

namespace robot::recording {

namespace {
constexpr std::size_t kFooterRecord = 1 + 8 + 8 + 8 + 4;
}

McapReader::~McapReader() {
  if (data_) munmap(const_cast<std::uint8_t*>(data_), size_);
}

std::string McapReader::open(const std::string& path) {
  path_ = path;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return path + ": cannot open: " + std::strerror(errno);
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    ::close(fd);
    return path + ": cannot stat: " + std::strerror(errno);
  }
  size_ = static_cast<std::size_t>(st.st_size);
  summary_.bytes = size_;
  if (size_ < 8 + 9) {
    ::close(fd);
    return path + ": not an MCAP file (too short: " + std::to_string(size_) + " bytes)";
  }
  void* m = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (m == MAP_FAILED) return path + ": cannot map: " + std::strerror(errno);
  data_ = static_cast<const std::uint8_t*>(m);
  if (std::memcmp(data_, kMcapMagic, sizeof kMcapMagic) != 0) return path + ": not an MCAP file (bad magic)";

  // A complete file ends with footer + magic; anything else was cut off.
  data_end_ = size_;
  summary_.truncated = true;
  if (size_ >= 8 + kFooterRecord + 8 && std::memcmp(data_ + size_ - 8, kMcapMagic, 8) == 0 &&
      data_[size_ - 8 - kFooterRecord] == static_cast<std::uint8_t>(Op::Footer)) {
    ByteReader f(data_ + size_ - 8 - kFooterRecord, kFooterRecord);
    std::uint8_t op = 0;
    std::uint64_t len = 0, summary_start = 0, summary_offset_start = 0;
    std::uint32_t crc = 0;
    f.get(op);
    f.get(len);
    f.get(summary_start);
    f.get(summary_offset_start);
    f.get(crc);
    if (summary_start > 0 && summary_start < size_) {
      const std::size_t crc_end = size_ - 8 - 4;
      if (crc != 0 && Crc32::of(data_ + summary_start, crc_end - summary_start) != crc)
        return path + ": summary CRC mismatch (the summary section is corrupt)";
    }
    summary_.truncated = false;
    data_end_ = summary_start > 0 ? summary_start : size_ - 8 - kFooterRecord;
  }
  // Parse once to fill the summary (channels, counts, time range) and check CRCs.
  return scan(nullptr);
}

std::string McapReader::read(const std::function<bool(const McapMessageView&)>& visit) { return scan(&visit); }

std::string McapReader::scan(const std::function<bool(const McapMessageView&)>* visit) {
  const bool counting = visit == nullptr;
  if (counting) {
    summary_.channels.clear();
    summary_.messages = summary_.complete_chunks = 0;
    summary_.first_ns = UINT64_MAX;
    summary_.last_ns = 0;
  }
  bool stop = false;
  Crc32 data_crc;  // the data section CRC covers the file from its first byte (magic) on
  data_crc.update(kMcapMagic, sizeof kMcapMagic);
  std::size_t pos = 8;
  std::uint64_t readable = pos;

  // One record's body; within a chunk, records are parsed the same way.
  auto handle = [&](std::uint8_t op, const std::uint8_t* body, std::uint64_t len, auto& self) -> std::string {
    ByteReader r(body, len);
    switch (static_cast<Op>(op)) {
      case Op::Schema: {
        std::uint16_t id = 0;
        SchemaInfo s;
        if (!r.get(id) || !r.str(s.name) || !r.str(s.encoding)) return "bad schema record";
        schemas_[id] = s;
        return {};
      }
      case Op::Channel: {
        std::uint16_t id = 0, schema = 0;
        std::string topic, enc;
        if (!r.get(id) || !r.get(schema) || !r.str(topic) || !r.str(enc)) return "bad channel record";
        McapChannelInfo& c = summary_.channels[id];
        if (c.topic.empty()) {
          c.id = id;
          c.topic = topic;
          c.message_encoding = enc;
          c.schema_name = schemas_.count(schema) ? schemas_[schema].name : "";
          c.schema_encoding = schemas_.count(schema) ? schemas_[schema].encoding : "";
        }
        return {};
      }
      case Op::Message: {
        McapMessageView m;
        std::uint16_t ch = 0;
        if (!r.get(ch) || !r.get(m.sequence) || !r.get(m.log_time_ns) || !r.get(m.publish_time_ns)) return "bad message record";
        auto it = summary_.channels.find(ch);
        if (it == summary_.channels.end()) return "message on channel " + std::to_string(ch) + " before its channel record";
        m.channel = &it->second;
        m.data = r.here();
        m.size = r.left();
        if (counting) {
          McapChannelInfo& c = it->second;
          if (c.messages == 0) c.first_ns = m.log_time_ns;
          c.last_ns = std::max(c.last_ns, m.log_time_ns);
          ++c.messages;
          ++summary_.messages;
          summary_.first_ns = std::min(summary_.first_ns, m.log_time_ns);
          summary_.last_ns = std::max(summary_.last_ns, m.log_time_ns);
        } else if (!(*visit)(m)) {
          stop = true;
        }
        return {};
      }
      case Op::Chunk: {
        std::uint64_t t0, t1, usize, rlen;
        std::uint32_t crc;
        std::string compression;
        if (!r.get(t0) || !r.get(t1) || !r.get(usize) || !r.get(crc) || !r.str(compression) || !r.get(rlen) || r.left() < rlen)
          return "bad chunk record";
        if (!compression.empty()) return "compressed chunks ('" + compression + "') are not supported";
        const std::uint8_t* recs = r.here();
        if (crc != 0 && Crc32::of(recs, rlen) != crc) return "chunk CRC mismatch";
        std::size_t p = 0;
        while (p < rlen && !stop) {
          if (rlen - p < 9) return "truncated record inside a chunk";
          const std::uint8_t rop = recs[p];
          std::uint64_t l = 0;
          std::memcpy(&l, recs + p + 1, 8);
          if (rlen - p - 9 < l) return "record overruns its chunk";
          const std::string e = self(rop, recs + p + 9, l, self);
          if (!e.empty()) return e;
          p += 9 + l;
        }
        if (counting) ++summary_.complete_chunks;
        return {};
      }
      default:
        return {};  // header, indexes, statistics, unknown: nothing to visit
    }
  };

  while (pos < data_end_ && !stop) {
    if (data_end_ - pos < 9) break;  // a partial record header: the file was cut here
    const std::uint8_t op = data_[pos];
    std::uint64_t len = 0;
    std::memcpy(&len, data_ + pos + 1, 8);
    if (data_end_ - pos - 9 < len) {
      if (!summary_.truncated) return path_ + ": record at byte " + std::to_string(pos) + " overruns the data section";
      break;  // the last record was being written when the recording stopped
    }
    if (op == static_cast<std::uint8_t>(Op::DataEnd)) {
      std::uint32_t crc = 0;
      if (len >= 4) std::memcpy(&crc, data_ + pos + 9, 4);
      if (crc != 0 && crc != data_crc.value()) return path_ + ": data section CRC mismatch";
      summary_.crcs_checked = true;
      readable = pos + 9 + len;
      break;
    }
    const std::string e = handle(op, data_ + pos + 9, len, handle);
    if (!e.empty()) {
      if (summary_.truncated && op == static_cast<std::uint8_t>(Op::Chunk)) break;  // torn final chunk
      return path_ + ": " + e + " (record at byte " + std::to_string(pos) + ")";
    }
    data_crc.update(data_ + pos, 9 + len);
    pos += 9 + len;
    readable = pos;
  }
  if (counting) {
    summary_.bytes_readable = readable;
    if (summary_.messages == 0) summary_.first_ns = 0;
  }
  return {};
}

}  // namespace robot::recording
