// McapReader against files written by McapWriter and then damaged: every damage is an error that names
// the file (or, for a cut-off recording, a truncated but readable file), never a read past the end.
#include "app/recording/mcap_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "app/recording/mcap_format.hpp"
#include "app/recording/mcap_writer.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/recording/test/mcap_edit.hpp"

using namespace robot::recording;
namespace edit = robot::recording::test;

namespace {

std::string temp_path(const char* tag) {
  return std::string(::testing::TempDir()) + "mcap_reader_" + tag + "_" + std::to_string(::getpid()) + ".mcap";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Two channels, JointState at 100 Hz and PoseStamped at 10 Hz, over `seconds`, in chunks of `chunk` bytes.
std::string recording(double seconds = 1.0, std::size_t chunk = 4096) {
  const std::string path = temp_path("w");
  McapWriter w;
  EXPECT_EQ(w.open(path, "ros2", chunk), "");
  const auto js = w.add_channel(w.add_schema(kJointStateSchema.name, "ros2msg", kJointStateSchema.text), "/wheels/joint_states", "cdr");
  const auto ps = w.add_channel(w.add_schema(kPoseStampedSchema.name, "ros2msg", kPoseStampedSchema.text), "/pose", "cdr");
  std::vector<std::uint8_t> buf;
  const std::vector<std::string> names{"left", "right"};
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    const std::int64_t t = 1'000'000'000 + i * 10'000'000LL;
    const double p[2] = {0.01 * i, 0.02 * i}, v[2] = {1, 2};
    encode_joint_state(buf, t, names, p, v, 2);
    w.write(js, static_cast<std::uint32_t>(i + 1), static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t), buf.data(), buf.size());
    if (i % 10 == 0) {
      encode_pose_stamped(buf, t, "world", planar_pose(0.1 * i, 0, 0));
      w.write(ps, static_cast<std::uint32_t>(i / 10 + 1), static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t), buf.data(),
              buf.size());
    }
  }
  EXPECT_EQ(w.close(), "");
  std::string b = slurp(path);
  std::remove(path.c_str());
  return b;
}

struct Opened {
  std::string error;
  McapSummary summary;
  std::uint64_t visited = 0;
};
Opened open_bytes(const std::string& b, const char* name = "test.mcap") {
  McapReader r;
  Opened o;
  o.error = r.open_memory(reinterpret_cast<const std::uint8_t*>(b.data()), b.size(), name);
  if (o.error.empty())
    o.error = r.read([&](const McapMessageView& m) {
      EXPECT_LE(m.size, b.size());
      ++o.visited;
      return true;
    });
  o.summary = r.summary();
  return o;
}

}  // namespace

TEST(McapReader, AGoodFileIsValidWithItsCrcsTimesAndIndexesChecked) {
  const std::string b = recording();
  const Opened o = open_bytes(b);
  ASSERT_EQ(o.error, "");
  EXPECT_FALSE(o.summary.truncated);
  EXPECT_EQ(o.summary.messages, 110u);
  EXPECT_EQ(o.visited, 110u);
  EXPECT_TRUE(o.summary.crcs_present);
  EXPECT_TRUE(o.summary.crcs_checked);
  EXPECT_EQ(o.summary.crcs_zero, 0u);
  EXPECT_GT(o.summary.crcs_verified, 3u);  // several chunks, data end, summary
  EXPECT_EQ(o.summary.indexed_messages, 110u);
  EXPECT_TRUE(o.summary.statistics_checked);
  EXPECT_EQ(o.summary.undecodable_records, 0u);
}

TEST(McapReader, ChannelsThatNeverPublishedAreOnlyInTheSummary) {
  const std::string path = temp_path("unused");
  McapWriter w;
  ASSERT_EQ(w.open(path), "");
  const auto js = w.add_channel(w.add_schema(kJointStateSchema.name, "ros2msg", kJointStateSchema.text), "/wheels/joint_states", "cdr");
  w.add_channel(w.add_schema(kImageSchema.name, "ros2msg", kImageSchema.text), "/camera/image", "cdr");  // never written
  std::vector<std::uint8_t> buf;
  const double p[2] = {0, 0};
  encode_joint_state(buf, 5, {"l", "r"}, p, p, 2);
  w.write(js, 1, 5, 5, buf.data(), buf.size());
  ASSERT_EQ(w.close(), "");
  const std::string b = slurp(path);
  std::remove(path.c_str());
  const Opened o = open_bytes(b);
  ASSERT_EQ(o.error, "");
  EXPECT_EQ(o.summary.channels.size(), 1u);  // the channels that carry messages
  EXPECT_TRUE(o.summary.statistics_checked);
}

TEST(McapReader, ZeroCrcsAreLegalButReportedAsNotPresent) {
  std::string b = recording();
  edit::zero_crcs(b);
  const Opened o = open_bytes(b);
  ASSERT_EQ(o.error, "");
  EXPECT_FALSE(o.summary.crcs_present);
  EXPECT_FALSE(o.summary.crcs_checked);
  EXPECT_GT(o.summary.crcs_zero, 3u);
}

TEST(McapReader, OneCorruptMessageByteFailsTheChunkCrc) {
  std::string b = recording();
  const auto msgs = edit::messages(b);
  const auto& m = edit::find_message(msgs, "/wheels/joint_states", 50);
  b[m.data + m.size - 3] ^= 0x40;
  const Opened o = open_bytes(b, "corrupt.mcap");
  EXPECT_NE(o.error.find("corrupt.mcap"), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("chunk CRC mismatch"), std::string::npos) << o.error;
}

TEST(McapReader, AFlippedLogTimeWithoutCrcsDisagreesWithItsChunkAndIndex) {
  std::string b = recording();
  edit::zero_crcs(b);
  const auto msgs = edit::messages(b);
  const auto& m = edit::find_message(msgs, "/wheels/joint_states", 50);
  b[m.pos + 9 + 6 + 6] ^= 0x37;  // a high byte of log_time: months later
  const Opened o = open_bytes(b, "late.mcap");
  EXPECT_NE(o.error.find("late.mcap"), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("outside its chunk's range"), std::string::npos) << o.error;
  // Within its chunk's range but not where its index has it: the index catches it.
  b = recording();
  edit::zero_crcs(b);
  b[m.pos + 9 + 6] ^= 0x01;  // 1 ns later
  const Opened o2 = open_bytes(b, "ns.mcap");
  EXPECT_NE(o2.error.find("its message index says"), std::string::npos) << o2.error;
}

TEST(McapReader, StatisticsThatDisagreeWithTheDataAreAnError) {
  std::string b = recording();
  edit::zero_crcs(b);
  const edit::Layout l = edit::layout(b);
  for (const auto& r : edit::records(b, l.summary_start, l.footer))
    if (r.op == 0x0B) edit::put_at<std::uint64_t>(b, r.pos + 9, 111);  // message_count
  const Opened o = open_bytes(b);
  EXPECT_NE(o.error.find("summary statistics count 111 messages"), std::string::npos) << o.error;
}

TEST(McapReader, AFooterPointingPastTheEndIsAnErrorNotACrash) {
  // The shape of the crash found by a hostile tester: data end opcode changed, footer's summary
  // start past the end of the file, file size a multiple of the page size.
  std::string b = recording();
  edit::Layout l = edit::layout(b);
  for (const auto& r : l.data)
    if (r.op == 0x0F) b[r.pos] = 0x10;
  std::string head = b.substr(0, l.footer);
  const std::size_t pad = (4096 - (head.size() + 9 + 29 + 8) % 4096) % 4096;
  head += '\x80';
  head.append(reinterpret_cast<const char*>(&pad), 8);
  head.append(pad, '\0');
  std::string footer = b.substr(l.footer, 29);
  const std::uint64_t past = head.size() + 29 + 8 + 4096;
  std::memcpy(footer.data() + 9, &past, 8);
  b = head + footer + b.substr(b.size() - 8);
  ASSERT_EQ(b.size() % 4096, 0u);
  const Opened o = open_bytes(b, "crash.mcap");
  EXPECT_NE(o.error.find("crash.mcap: footer points its summary at byte"), std::string::npos) << o.error;
  // With the footer intact, the changed data end opcode alone is caught too.
  std::string c = recording();
  for (const auto& r : edit::layout(c).data)
    if (r.op == 0x0F) c[r.pos] = 0x10;
  EXPECT_NE(open_bytes(c).error.find("does not end with a data end record"), std::string::npos);
}

TEST(McapReader, MagicPlusRandomBytesIsNotAnMcapFile) {
  std::mt19937 rng(5);
  std::string b(reinterpret_cast<const char*>(kMcapMagic), 8);
  for (int i = 0; i < 1 << 20; ++i) b += static_cast<char>(rng());
  const Opened o = open_bytes(b, "random.mcap");
  EXPECT_NE(o.error.find("random.mcap: not an MCAP file"), std::string::npos) << o.error;
  // Behind a valid header, random bytes are still no cut-off recording.
  std::string good = recording();
  const std::string header = good.substr(0, 8 + 9 + edit::get_at<std::uint64_t>(good, 9));
  const Opened o2 = open_bytes(header + b.substr(8), "random2.mcap");
  EXPECT_NE(o2.error.find("random2.mcap"), std::string::npos) << o2.error;
}

TEST(McapReader, ACutOffRecordingIsTruncatedButReadableAtEveryCut) {
  const std::string b = recording(1.0, 2048);
  const std::uint64_t all = open_bytes(b).summary.messages;
  std::uint64_t last = 0;
  for (std::size_t cut = 40; cut < b.size() - 8; cut += 97) {
    const Opened o = open_bytes(b.substr(0, cut));
    ASSERT_EQ(o.error, "") << "cut at " << cut;
    ASSERT_TRUE(o.summary.truncated);
    EXPECT_GE(o.summary.messages, last);
    EXPECT_LE(o.summary.messages, all);
    last = o.summary.messages;
  }
  EXPECT_GT(last, all / 2);
  // A crash can leave the file's tail zero-filled: that is the cut too.
  for (std::size_t cut = 40; cut < b.size() - 8; cut += 101) {
    const Opened o = open_bytes(b.substr(0, cut) + std::string(5000, '\0'));
    ASSERT_EQ(o.error, "") << "zeros from " << cut;
    EXPECT_TRUE(o.summary.truncated);
  }
}

TEST(McapReader, EverySingleByteDamageIsReadOrRefusedNeverOverread) {
  // Small file, CRCs off so the damage reaches the parsers; run under ASan in the sanitizer build.
  std::string b = recording(0.2, 1 << 20);
  edit::zero_crcs(b);
  int refused = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (std::uint8_t x : {0x01, 0x80, 0xFF}) {
      std::string d = b;
      d[i] = static_cast<char>(d[i] ^ x);
      const Opened o = open_bytes(d, "d.mcap");
      if (!o.error.empty()) {
        ++refused;
        EXPECT_EQ(o.error.rfind("d.mcap: ", 0), 0u) << o.error;
      }
    }
  }
  EXPECT_GT(refused, 0);
}

TEST(McapReader, DirectoriesAndMissingFilesAreRefusedByName) {
  McapReader r;
  const std::string e = r.open(::testing::TempDir());
  EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
  McapReader r2;
  EXPECT_NE(r2.open("/nonexistent/x.mcap").find("/nonexistent/x.mcap: cannot open"), std::string::npos);
  McapReader r3;
  EXPECT_NE(r3.open("/dev/zero").find("not a regular file"), std::string::npos);
}

TEST(RosMessageCheck, RecordedTypesDecodeAndDamagedOnesDoNot) {
  std::vector<std::uint8_t> buf;
  const std::vector<std::string> names{"left", "right"};
  const double p[2] = {1, 2}, v[2] = {3, 4};
  encode_joint_state(buf, 5, names, p, v, 2);
  EXPECT_EQ(check_message(kJointStateSchema.name, "cdr", buf.data(), buf.size()), MessageCheck::Decoded);
  EXPECT_EQ(check_message(kJointStateSchema.name, "cdr", buf.data(), buf.size() - 5), MessageCheck::Undecodable);
  buf[16] = 'X';  // the empty frame id's NUL (after 4 bytes encapsulation, 8 stamp, 4 length)
  EXPECT_EQ(check_message(kJointStateSchema.name, "cdr", buf.data(), buf.size()), MessageCheck::Undecodable);
  EXPECT_EQ(check_message("other/msg/Thing", "cdr", buf.data(), buf.size()), MessageCheck::Unknown);
  robot::hal::BaseCommand c;
  c.wheel_rate_radps[0] = 1.5;
  c.enable = true;
  encode_base_command(buf, c);
  robot::hal::BaseCommand d;
  ASSERT_TRUE(decode_base_command(buf.data(), buf.size(), d));
  EXPECT_EQ(d.wheel_rate_radps[0], 1.5);
  EXPECT_TRUE(d.enable);
}
