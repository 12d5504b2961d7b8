#include "app/robot/mcap_info.hpp"

#include <cmath>
#include <cstdio>

#include "app/recording/mcap_reader.hpp"
#include "app/report/json_writer.hpp"

namespace robot::app {

int mcap_info(const std::string& path, bool json) {
  recording::McapReader reader;
  const std::string err = reader.open(path);
  if (!err.empty()) {
    std::fprintf(stderr, "robot info: %s\n", err.c_str());
    if (json) std::printf("{\"file\": %s, \"valid\": false, \"error\": %s}\n", JsonWriter::escape(path).c_str(), JsonWriter::escape(err).c_str());
    return 2;
  }
  const recording::McapSummary& s = reader.summary();
  const double duration = s.messages ? static_cast<double>(s.last_ns - s.first_ns) * 1e-9 : 0.0;
  if (json) {
    JsonWriter j;
    j.begin_object().value("file", path).value("valid", true).value("truncated", s.truncated);
    j.value("bytes", s.bytes).value("bytes_readable", s.bytes_readable).value("complete_chunks", s.complete_chunks);
    j.value("messages", s.messages).value("start_s", s.first_ns * 1e-9).value("end_s", s.last_ns * 1e-9).value("duration_s", duration);
    j.value("crcs_checked", s.crcs_checked);
    j.begin_array("channels");
    for (const auto& [id, c] : s.channels) {
      const double span = static_cast<double>(c.last_ns - c.first_ns) * 1e-9;
      j.begin_object().value("topic", c.topic).value("schema", c.schema_name).value("encoding", c.message_encoding);
      const double rate = span > 0 ? static_cast<double>(c.messages - 1) / span : 0.0;
      j.value("messages", c.messages).value("rate_hz", std::round(rate * 1000.0) / 1000.0).end_object();
    }
    j.end_array().end_object();
    std::string out = j.str();
    for (char& ch : out)
      if (ch == '\n') ch = ' ';
    std::printf("%s\n", out.c_str());
  } else {
    std::printf("%s: %llu messages in %zu channels, %.3f s .. %.3f s (%.1f s), %llu chunks%s\n", path.c_str(),
                static_cast<unsigned long long>(s.messages), s.channels.size(), s.first_ns * 1e-9, s.last_ns * 1e-9, duration,
                static_cast<unsigned long long>(s.complete_chunks),
                s.truncated ? "  TRUNCATED: no footer, read up to the last complete chunk" : "");
    if (s.truncated)
      std::printf("  readable: %llu of %llu bytes\n", static_cast<unsigned long long>(s.bytes_readable), static_cast<unsigned long long>(s.bytes));
    for (const auto& [id, c] : s.channels) {
      const double span = static_cast<double>(c.last_ns - c.first_ns) * 1e-9;
      std::printf("  %-36s %-32s %8llu msgs  %7.2f Hz\n", c.topic.c_str(), c.schema_name.c_str(),
                  static_cast<unsigned long long>(c.messages), span > 0 ? (c.messages - 1) / span : 0.0);
    }
  }
  return 0;
}

}  // namespace robot::app
