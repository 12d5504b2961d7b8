#pragma once
// Reads MCAP files written by McapWriter (and any uncompressed MCAP): validates them and visits every
// message in file order.
//
// Nothing in the file is trusted. Every length (record headers, strings, maps and arrays inside a
// record, chunk records, summary offsets, the footer) is checked against the mapping and against the
// record it sits in; a file that does not hold together is an error naming the file, the byte and
// what is wrong, never a read past the end. CRCs are verified where the writer computed them (MCAP
// allows 0, "not computed"); the summary says which were there.
//
// Times are cross-checked against the file's own redundant records: each message's log time must
// lie in its chunk's [message_start_time, message_end_time], agree with its message index entry, and
// the messages as a whole must match the summary's statistics (count, first and last time, per
// channel counts) and chunk indexes. One flipped timestamp in a file without CRCs therefore fails
// where a CRC would have: it cannot silently stretch a 2 s recording into months.
//
// A file without a valid footer (cut off while recording) is read record by record up to its last
// complete one and reported as truncated. What may follow the cut is a partial record of a known
// type or a zero-filled tail (a crash before the page cache reached the disk); anything else is not
// a recording that was cut off but garbage, and an error.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace robot::recording {

struct McapChannelInfo {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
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
  bool truncated = false;           // no valid footer: read up to the last complete record
  std::uint64_t complete_chunks = 0;
  std::uint64_t messages = 0;
  std::uint64_t first_ns = 0, last_ns = 0;
  std::uint64_t bytes = 0, bytes_readable = 0;
  // CRC fields (chunks, data section, summary, attachments) that were non-zero and matched, and those
  // the writer left at 0. A mismatch is an error, so these only describe files that passed.
  std::uint64_t crcs_verified = 0, crcs_zero = 0;
  bool crcs_present = false;        // at least one CRC was computed by the writer (and matched)
  bool crcs_checked = false;        // every CRC field of the file was computed and matched
  std::uint64_t undecodable_records = 0;  // records of opcodes this reader does not know (skipped)
  std::uint64_t indexed_messages = 0;     // messages whose log time and offset a message index confirmed
  bool statistics_checked = false;        // the summary's statistics matched the data section
  std::map<std::uint16_t, McapChannelInfo> channels;
};

class McapReader {
 public:
  McapReader() = default;
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;
  ~McapReader();

  // Maps and validates the file. Returns an empty string or what is wrong with it (which file and why).
  std::string open(const std::string& path);
  // The same on bytes the caller keeps alive while the reader is used; `name` stands for the file in errors.
  std::string open_memory(const std::uint8_t* data, std::size_t size, const std::string& name);
  // Calls `visit` for every message in file order; stops early if it returns false.
  // Returns an empty string or the corruption found.
  std::string read(const std::function<bool(const McapMessageView&)>& visit);
  const McapSummary& summary() const { return summary_; }

 private:
  using Visit = std::function<bool(const McapMessageView&)>;
  struct ChunkContext;
  struct ChunkSeen {
    std::uint64_t offset, length, start_ns, end_ns, records_length;
  };
  struct IndexedMessage {
    std::uint64_t offset;  // within the chunk's records
    std::uint16_t channel;
    std::uint64_t log_time_ns;
  };

  std::string validate();
  std::string check_footer();
  std::string scan(const Visit* visit);
  std::string record(std::uint8_t op, std::uint64_t pos, const std::uint8_t* body, std::uint64_t len, const Visit* visit,
                     ChunkContext* chunk);
  std::string chunk(std::uint64_t pos, const std::uint8_t* body, std::uint64_t len, const Visit* visit);
  std::string message_index(const std::uint8_t* body, std::uint64_t len, bool validating);
  std::string schema(const std::uint8_t* body, std::uint64_t len, bool add);
  std::string channel(const std::uint8_t* body, std::uint64_t len, bool add);
  std::string check_summary();
  std::string summary_record(std::uint8_t op, std::uint64_t pos, const std::uint8_t* body, std::uint64_t len);
  std::string statistics(const std::uint8_t* body, std::uint64_t len);
  std::string chunk_index(const std::uint8_t* body, std::uint64_t len);
  std::string points_at(std::uint64_t offset, std::uint64_t length, std::uint8_t op, const char* what) const;
  void count_crc(bool present) {
    if (present) ++summary_.crcs_verified; else ++summary_.crcs_zero;
  }

  std::string path_, error_;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::uint64_t header_end_ = 0;          // first byte after the header record
  std::uint64_t data_end_ = 0;            // where the data section's records end
  std::uint64_t footer_pos_ = 0, summary_start_ = 0, summary_offset_start_ = 0;
  bool stop_ = false;
  McapSummary summary_;
  struct SchemaInfo {
    std::string name, encoding;
  };
  std::map<std::uint16_t, SchemaInfo> schemas_;
  std::vector<ChunkSeen> chunks_;                  // in file order (so sorted by offset)
  std::vector<IndexedMessage> last_chunk_messages_;  // the chunk its message indexes follow
  bool have_last_chunk_ = false;
};

}  // namespace robot::recording
