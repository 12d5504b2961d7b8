#include "app/robot/mcap_info.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/recording/stamp_consistency.hpp"
#include "app/report/json_writer.hpp"

namespace robot::app {

int mcap_info(const std::string& path, bool json) {
  recording::McapReader reader;
  std::string err = reader.open(path);
  // Second pass: the messages of the types robotd records must decode; count those that do not.
  // Their header stamps must agree with their log times (recording/stamp_consistency.hpp).
  std::uint64_t undecodable_messages = 0, decoded_messages = 0;
  std::map<std::uint16_t, recording::StampConsistency> stamps;
  if (err.empty())
    err = reader.read([&](const recording::McapMessageView& m) {
      std::int64_t stamp = 0;
      switch (recording::check_message(m.channel->schema_name, m.channel->message_encoding, m.data, m.size, &stamp)) {
        case recording::MessageCheck::Decoded:
          ++decoded_messages;
          stamps[m.channel->id].add(stamp, m.log_time_ns);
          break;
        case recording::MessageCheck::Undecodable: ++undecodable_messages; break;
        case recording::MessageCheck::Unknown: break;
      }
      return true;
    });
  if (!err.empty()) {
    std::fprintf(stderr, "robot info: %s\n", err.c_str());
    if (json) std::printf("{\"file\": %s, \"valid\": false, \"error\": %s}\n", JsonWriter::escape(path).c_str(), JsonWriter::escape(err).c_str());
    return 2;
  }
  std::uint64_t implausible_stamps = 0;
  for (const auto& [id, c] : stamps) implausible_stamps += c.outliers().size();
  const recording::McapSummary& s = reader.summary();
  const double duration = s.messages ? static_cast<double>(s.last_ns - s.first_ns) * 1e-9 : 0.0;
  if (json) {
    JsonWriter j;
    j.begin_object().value("file", path).value("valid", true).value("truncated", s.truncated);
    j.value("bytes", s.bytes).value("bytes_readable", s.bytes_readable).value("complete_chunks", s.complete_chunks);
    j.value("messages", s.messages).value("start_s", s.first_ns * 1e-9).value("end_s", s.last_ns * 1e-9).value("duration_s", duration);
    j.value("crcs_checked", s.crcs_checked).value("crcs_present", s.crcs_present);
    j.value("crcs_verified", s.crcs_verified).value("crcs_zero", s.crcs_zero);
    j.value("statistics_checked", s.statistics_checked).value("indexed_messages", s.indexed_messages);
    j.value("undecodable_records", s.undecodable_records).value("decoded_messages", decoded_messages);
    j.value("undecodable_messages", undecodable_messages).value("implausible_stamps", implausible_stamps);
    j.begin_array("channels");
    for (const auto& [id, c] : s.channels) {
      const double span = static_cast<double>(c.last_ns - c.first_ns) * 1e-9;
      j.begin_object().value("topic", c.topic).value("schema", c.schema_name).value("encoding", c.message_encoding);
      const double rate = span > 0 ? static_cast<double>(c.messages - 1) / span : 0.0;
      j.value("messages", c.messages).value("rate_hz", std::round(rate * 1000.0) / 1000.0).end_object();
    }
    j.end_array().end_object();
    std::string out = j.line();
    std::printf("%s\n", out.c_str());
  } else {
    std::printf("%s: %llu messages in %zu channels, %.3f s .. %.3f s (%.1f s), %llu chunks%s\n", path.c_str(),
                static_cast<unsigned long long>(s.messages), s.channels.size(), s.first_ns * 1e-9, s.last_ns * 1e-9, duration,
                static_cast<unsigned long long>(s.complete_chunks),
                s.truncated ? "  TRUNCATED: no footer, read up to the last complete chunk" : "");
    if (s.truncated)
      std::printf("  readable: %llu of %llu bytes\n", static_cast<unsigned long long>(s.bytes_readable), static_cast<unsigned long long>(s.bytes));
    std::printf("  CRCs: %s (%llu verified, %llu left at 0 by the writer)\n",
                s.crcs_checked ? "present and checked" : s.crcs_present ? "partly present, those checked" : "absent (not computed): not checked",
                static_cast<unsigned long long>(s.crcs_verified), static_cast<unsigned long long>(s.crcs_zero));
    if (s.undecodable_records || undecodable_messages)
      std::printf("  UNDECODABLE: %llu records of unknown type skipped, %llu messages that do not decode as their schema\n",
                  static_cast<unsigned long long>(s.undecodable_records), static_cast<unsigned long long>(undecodable_messages));
    if (implausible_stamps)
      std::printf("  IMPLAUSIBLE STAMPS: %llu messages stamped more than %.0f s away from their log time (beyond their topic's offset)\n",
                  static_cast<unsigned long long>(implausible_stamps), recording::StampConsistency::kSlackS);
    for (const auto& [id, c] : s.channels) {
      const double span = static_cast<double>(c.last_ns - c.first_ns) * 1e-9;
      std::printf("  %-36s %-32s %8llu msgs  %7.2f Hz\n", c.topic.c_str(), c.schema_name.c_str(),
                  static_cast<unsigned long long>(c.messages), span > 0 ? (c.messages - 1) / span : 0.0);
    }
  }
  return 0;
}

}  // namespace robot::app
