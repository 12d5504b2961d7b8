#include "app/recording/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "app/recording/byte_buffer.hpp"
#include "app/recording/mcap_format.hpp"

namespace robot::recording {

namespace {
// Writes the opcode and a zero u64 length, which end_record() overwrites once the body is known;
// returns where that length sits.
std::size_t begin_record(ByteWriter& w, Op op) {
  w.put<std::uint8_t>(static_cast<std::uint8_t>(op));
  const std::size_t at = w.size();
  w.put<std::uint64_t>(0);
  return at;
}
void end_record(ByteWriter& w, std::size_t len_at) {
  w.patch<std::uint64_t>(len_at, static_cast<std::uint64_t>(w.size() - len_at - 8));
}
}  // namespace

McapWriter::~McapWriter() {
  if (fd_ >= 0) close();
}

std::string McapWriter::open(const std::string& path, const std::string& profile, std::size_t chunk_bytes) {
  path_ = path;
  chunk_bytes_ = chunk_bytes;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return error_ = "cannot create " + path + ": " + std::strerror(errno);
  std::vector<std::uint8_t> head;
  ByteWriter w(head);
  w.bytes(kMcapMagic, sizeof kMcapMagic);
  const std::size_t at = begin_record(w, Op::Header);
  w.str(profile);
  w.str("robotd");
  end_record(w, at);
  chunk_.reserve(chunk_bytes_ + (1 << 16));
  if (!emit(head)) return error_;
  return {};
}

bool McapWriter::emit(const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error_ = "write to " + path_ + " failed: " + std::strerror(errno);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  data_crc_.update(bytes.data(), bytes.size());
  offset_ += bytes.size();
  return true;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 is reserved
  schemas_.push_back({id, name, encoding, data});
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& enc) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, enc});
  return id;
}

void McapWriter::put_schema(std::vector<std::uint8_t>& out, const SchemaRec& s) {
  ByteWriter w(out);
  const std::size_t at = begin_record(w, Op::Schema);
  w.put<std::uint16_t>(s.id);
  w.str(s.name);
  w.str(s.encoding);
  w.str(s.data);  // uint32 length-prefixed bytes: same layout as a string
  end_record(w, at);
}

void McapWriter::put_channel(std::vector<std::uint8_t>& out, const ChannelRec& c) {
  ByteWriter w(out);
  const std::size_t at = begin_record(w, Op::Channel);
  w.put<std::uint16_t>(c.id);
  w.put<std::uint16_t>(c.schema_id);
  w.str(c.topic);
  w.str(c.encoding);
  w.put<std::uint32_t>(0);  // metadata: empty map
  end_record(w, at);
}

bool McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (fd_ < 0 || !error_.empty() || channel_id >= channels_.size()) return false;
  const ChannelRec& ch = channels_[channel_id];
  if (!chunk_channels_.count(channel_id)) {
    if (ch.schema_id != 0 && !chunk_schemas_.count(ch.schema_id)) {
      put_schema(chunk_, schemas_[ch.schema_id - 1]);
      chunk_schemas_.insert(ch.schema_id);
    }
    put_channel(chunk_, ch);
    chunk_channels_.insert(channel_id);
  }
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  ByteWriter w(chunk_);
  const std::size_t at = begin_record(w, Op::Message);
  w.put<std::uint16_t>(channel_id);
  w.put<std::uint32_t>(sequence);
  w.put<std::uint64_t>(log_time);
  w.put<std::uint64_t>(publish_time);
  w.bytes(data, size);
  end_record(w, at);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++channel_counts_[channel_id];
  ++message_count_;
  if (chunk_.size() >= chunk_bytes_) return flush_chunk();
  return true;
}

bool McapWriter::flush_chunk() {
  if (chunk_.empty()) return true;
  scratch_.clear();
  ByteWriter w(scratch_);
  const std::uint64_t chunk_offset = offset_;
  const std::size_t at = begin_record(w, Op::Chunk);
  w.put<std::uint64_t>(chunk_start_);
  w.put<std::uint64_t>(chunk_end_);
  w.put<std::uint64_t>(chunk_.size());
  w.put<std::uint32_t>(Crc32::of(chunk_.data(), chunk_.size()));
  w.str("");  // no compression
  w.put<std::uint64_t>(chunk_.size());
  w.bytes(chunk_.data(), chunk_.size());
  end_record(w, at);
  const std::uint64_t chunk_length = scratch_.size();

  ChunkIndexRec ci{chunk_start_, chunk_end_, chunk_offset, chunk_length, 0, {}, chunk_.size()};
  std::uint64_t index_start = chunk_offset + chunk_length;
  for (const auto& [channel, entries] : chunk_index_) {
    ci.index_offsets[channel] = chunk_offset + scratch_.size();
    const std::size_t mi = begin_record(w, Op::MessageIndex);
    w.put<std::uint16_t>(channel);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      w.put<std::uint64_t>(t);
      w.put<std::uint64_t>(off);
    }
    end_record(w, mi);
  }
  ci.index_length = chunk_offset + scratch_.size() - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_schemas_.clear();
  chunk_channels_.clear();
  chunk_start_ = UINT64_MAX;
  chunk_end_ = 0;
  return emit(scratch_);
}

std::string McapWriter::close() {
  if (fd_ < 0) return error_;
  if (error_.empty() && flush_chunk()) {
    std::vector<std::uint8_t> tail;
    ByteWriter w(tail);
    {
      const std::size_t at = begin_record(w, Op::DataEnd);
      w.put<std::uint32_t>(data_crc_.value());  // CRC of everything before this record
      end_record(w, at);
    }
    const std::uint64_t summary_start = offset_ + tail.size();
    struct Group {
      Op op;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Op op, auto&& body) {
      const std::uint64_t start = offset_ + tail.size();
      body();
      const std::uint64_t len = offset_ + tail.size() - start;
      if (len > 0) groups.push_back({op, start, len});
    };
    group(Op::Schema, [&] { for (const auto& s : schemas_) put_schema(tail, s); });
    group(Op::Channel, [&] { for (const auto& c : channels_) put_channel(tail, c); });
    group(Op::Statistics, [&] {
      const std::size_t at = begin_record(w, Op::Statistics);
      w.put<std::uint64_t>(message_count_);
      w.put<std::uint16_t>(static_cast<std::uint16_t>(schemas_.size()));
      w.put<std::uint32_t>(static_cast<std::uint32_t>(channels_.size()));
      w.put<std::uint32_t>(0);  // attachments
      w.put<std::uint32_t>(0);  // metadata
      w.put<std::uint32_t>(static_cast<std::uint32_t>(chunk_indexes_.size()));
      w.put<std::uint64_t>(message_count_ ? first_time_ : 0);
      w.put<std::uint64_t>(message_count_ ? last_time_ : 0);
      w.put<std::uint32_t>(static_cast<std::uint32_t>(channel_counts_.size() * 10));
      for (const auto& [ch, n] : channel_counts_) {
        w.put<std::uint16_t>(ch);
        w.put<std::uint64_t>(n);
      }
      end_record(w, at);
    });
    group(Op::ChunkIndex, [&] {
      for (const auto& ci : chunk_indexes_) {
        const std::size_t at = begin_record(w, Op::ChunkIndex);
        w.put<std::uint64_t>(ci.start_time);
        w.put<std::uint64_t>(ci.end_time);
        w.put<std::uint64_t>(ci.offset);
        w.put<std::uint64_t>(ci.length);
        w.put<std::uint32_t>(static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
        for (const auto& [ch, off] : ci.index_offsets) {
          w.put<std::uint16_t>(ch);
          w.put<std::uint64_t>(off);
        }
        w.put<std::uint64_t>(ci.index_length);
        w.str("");
        w.put<std::uint64_t>(ci.size);  // compressed size = uncompressed size
        w.put<std::uint64_t>(ci.size);
        end_record(w, at);
      }
    });
    const std::uint64_t summary_offset_start = offset_ + tail.size();
    for (const Group& g : groups) {
      const std::size_t at = begin_record(w, Op::SummaryOffset);
      w.put<std::uint8_t>(static_cast<std::uint8_t>(g.op));
      w.put<std::uint64_t>(g.start);
      w.put<std::uint64_t>(g.length);
      end_record(w, at);
    }
    // Footer: its CRC covers the summary through the footer's summary_offset_start field.
    const std::size_t footer_at = tail.size();
    w.put<std::uint8_t>(static_cast<std::uint8_t>(Op::Footer));
    w.put<std::uint64_t>(8 + 8 + 4);
    w.put<std::uint64_t>(summary_start);
    w.put<std::uint64_t>(summary_offset_start);
    const std::size_t summary_begin = static_cast<std::size_t>(summary_start - offset_);
    (void)footer_at;
    w.put<std::uint32_t>(Crc32::of(tail.data() + summary_begin, tail.size() - summary_begin));
    w.bytes(kMcapMagic, sizeof kMcapMagic);
    emit(tail);
  }
  if (::close(fd_) != 0 && error_.empty()) error_ = "closing " + path_ + " failed: " + std::strerror(errno);
  fd_ = -1;
  return error_;
}

}  // namespace robot::recording
