// libFuzzer target: arbitrary bytes as an MCAP file into McapReader (validation, then a visit of every
// message), and each message into the decoder of its schema, as `robot info` does.
#include <cstddef>
#include <cstdint>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robot::recording;
  McapReader reader;
  if (!reader.open_memory(data, size, "fuzz.mcap").empty()) return 0;
  std::uint64_t seen = 0;
  reader.read([&](const McapMessageView& m) {
    if (m.data < data || m.data + m.size > data + size) __builtin_trap();  // a view outside the input
    std::int64_t stamp = 0;
    check_message(m.channel->schema_name, m.channel->message_encoding, m.data, m.size, &stamp);
    ++seen;
    return true;
  });
  if (seen != reader.summary().messages) __builtin_trap();  // the visit and the validation disagree
  return 0;
}
