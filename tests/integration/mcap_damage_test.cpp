// The offline tools on damaged recordings, as a hostile tester made them (issue 10): each is refused
// with exit 2 and a message naming the file, at once — no crash, no months-long replay, no garbage
// called valid. Wall times are printed (loose bound here; the figure is what matters).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "app/recording/test/mcap_edit.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::JsonParser;
using robot::test::last_line;
using robot::test::read_file;
using robot::test::write_file;
namespace edit = robot::recording::test;

namespace {

class McapDamage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = robot::test::make_temp_dir("mcap-damage");
    good_ = dir_ + "/square.mcap";
    const auto p = robot::test::run_args({ROBOT_BIN, "sim", "square", "--seconds", "2", "--out", good_});
    ASSERT_EQ(p.exit_code, 0) << p.err;
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::string dir_, good_;

  struct Timed {
    robot::test::ProcessResult p;
    double seconds = 0;
  };
  static Timed run(const std::vector<std::string>& argv) {
    const auto t0 = std::chrono::steady_clock::now();
    Timed t;
    robot::test::RunSpec spec;
    spec.argv = argv;
    spec.timeout_s = 60;
    t.p = robot::test::run_process(spec);
    t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %-60s exit %d in %.3f s\n", (argv[1] + " " + (argv.size() > 2 ? argv[2] : "")).c_str(), t.p.exit_code, t.seconds);
    std::fflush(stdout);  // before the next fork
    return t;
  }
  // Every tool that reads recordings refuses `path` quickly, naming it (and `what`, if given).
  static void all_tools_refuse(const std::string& path, const std::string& what) {
    const std::vector<std::vector<std::string>> commands = {{ROBOT_BIN, "info", path},
                                                            {ROBOT_BIN, "replay", path},
                                                            {ROBOT_BIN, "tof-odometry", path},
                                                            {ROBOTD_BIN, "--replay", path}};
    for (const auto& argv : commands) {
      const Timed t = run(argv);
      EXPECT_EQ(t.p.exit_code, 2) << argv[1] << ": " << t.p.err;
      EXPECT_EQ(t.p.term_signal, 0) << argv[1];
      EXPECT_NE(t.p.err.find(path), std::string::npos) << argv[1] << ": " << t.p.err;
      if (!what.empty()) {
        EXPECT_NE(t.p.err.find(what), std::string::npos) << argv[1] << ": " << t.p.err;
      }
      EXPECT_LT(t.seconds, 10.0) << argv[1];  // loose: about 0.1 s here, the issue asks < 2 s
    }
  }
};
std::string McapDamage::dir_, McapDamage::good_;

}  // namespace

TEST_F(McapDamage, FooterPointingPastTheEndIsRefusedNotACrash) {
  // Data end opcode changed, footer's summary start past the end, size a multiple of 4096: the
  // old reader read past its mapping (SIGSEGV where the next page was unmapped).
  std::string b = read_file(good_);
  const edit::Layout l = edit::layout(b);
  for (const auto& r : l.data)
    if (r.op == 0x0F) b[r.pos] = 0x10;
  std::string head = b.substr(0, l.footer);
  const std::uint64_t pad = (4096 - (head.size() + 9 + 29 + 8) % 4096) % 4096;
  head += '\x80';
  head.append(reinterpret_cast<const char*>(&pad), 8);
  head.append(pad, '\0');
  std::string footer = b.substr(l.footer, 29);
  const std::uint64_t past = head.size() + 29 + 8 + 4096;
  edit::put_at<std::uint64_t>(footer, 9, past);
  edit::put_at<std::uint32_t>(footer, 25, 0);
  b = head + footer + b.substr(b.size() - 8);
  ASSERT_EQ(b.size() % 4096, 0u);
  const std::string path = dir_ + "/footer_past_end.mcap";
  write_file(path, b);
  all_tools_refuse(path, "footer points its summary at byte");
}

TEST_F(McapDamage, OneFlippedStampWithoutCrcsIsRefusedNotAMonthsLongReplay) {
  // CRCs 0 ("not computed", legal), then one wheel reading's stamp seconds 2 -> 15466498: the old
  // replay ran for minutes and robotd reported "replayed 15466498.8 s".
  std::string b = read_file(good_);
  edit::zero_crcs(b);
  const auto msgs = edit::messages(b);
  const auto& m = edit::find_message(msgs, "/wheels/joint_states", 150);
  b[m.data + 4 + 2] = static_cast<char>(b[m.data + 4 + 2] ^ 0xEC);  // after the 4-byte CDR encapsulation
  const std::string path = dir_ + "/flipped_stamp.mcap";
  write_file(path, b);
  for (const char* tool : {"replay", "tof-odometry"}) {
    const Timed t = run({ROBOT_BIN, tool, path});
    EXPECT_EQ(t.p.exit_code, 2) << t.p.err;
    EXPECT_NE(t.p.err.find(path + ": implausible time: message 150 on /wheels/joint_states"), std::string::npos) << t.p.err;
    EXPECT_LT(t.seconds, 10.0);
  }
  const Timed d = run({ROBOTD_BIN, "--replay", path});
  EXPECT_EQ(d.p.exit_code, 2) << d.p.err;
  EXPECT_NE(d.p.err.find(path + ": implausible time"), std::string::npos) << d.p.err;
  EXPECT_EQ(d.p.err.find("replayed"), std::string::npos) << d.p.err;
  EXPECT_LT(d.seconds, 10.0);
  // `robot info` reads the container (valid) but flags the stamp.
  const auto info = JsonParser::parse(last_line(run({ROBOT_BIN, "info", path, "--json"}).p.out));
  EXPECT_TRUE(info["valid"].b);
  EXPECT_EQ(info["implausible_stamps"].num, 1.0);
  // A flipped log time (the MCAP record's own) disagrees with its chunk and its message index.
  std::string c = read_file(good_);
  edit::zero_crcs(c);
  c[m.pos + 9 + 6 + 6] = static_cast<char>(c[m.pos + 9 + 6 + 6] ^ 0x37);
  const std::string path2 = dir_ + "/flipped_log_time.mcap";
  write_file(path2, c);
  all_tools_refuse(path2, "outside its chunk's range");
}

TEST_F(McapDamage, MagicPlusAMegabyteOfRandomBytesIsNotValid) {
  std::string b = read_file(good_).substr(0, 8);
  std::mt19937 rng(10);
  for (int i = 0; i < 1 << 20; ++i) b += static_cast<char>(rng());
  const std::string path = dir_ + "/random.mcap";
  write_file(path, b);
  const Timed t = run({ROBOT_BIN, "info", path, "--json"});
  EXPECT_EQ(t.p.exit_code, 2);
  const auto j = JsonParser::parse(last_line(t.p.out));
  EXPECT_FALSE(j["valid"].b);
  EXPECT_NE(j["error"].str.find(path + ": not an MCAP file"), std::string::npos) << j["error"].str;
  all_tools_refuse(path, "not an MCAP file");
}

TEST_F(McapDamage, ZeroCrcsAreReportedAsNeitherPresentNorChecked) {
  std::string b = read_file(good_);
  edit::zero_crcs(b);
  const std::string path = dir_ + "/zero_crcs.mcap";
  write_file(path, b);
  const Timed t = run({ROBOT_BIN, "info", path, "--json"});
  ASSERT_EQ(t.p.exit_code, 0) << t.p.err;
  const auto j = JsonParser::parse(last_line(t.p.out));
  EXPECT_TRUE(j["valid"].b);
  EXPECT_FALSE(j["crcs_present"].b);
  EXPECT_FALSE(j["crcs_checked"].b);
  EXPECT_EQ(j["crcs_verified"].num, 0.0);
  EXPECT_GE(j["crcs_zero"].num, 3.0);  // chunk, data section, summary
  // ... and the intact file as both, with every message indexed, decoded and counted.
  const auto g = JsonParser::parse(last_line(run({ROBOT_BIN, "info", good_, "--json"}).p.out));
  EXPECT_TRUE(g["crcs_present"].b);
  EXPECT_TRUE(g["crcs_checked"].b);
  EXPECT_TRUE(g["statistics_checked"].b);
  EXPECT_EQ(g["indexed_messages"].num, g["messages"].num);
  EXPECT_EQ(g["decoded_messages"].num, g["messages"].num);
  EXPECT_EQ(g["undecodable_messages"].num, 0.0);
  EXPECT_EQ(g["undecodable_records"].num, 0.0);
  EXPECT_EQ(g["implausible_stamps"].num, 0.0);
}

TEST_F(McapDamage, OneCorruptMessageByteWithCrcsIsFlagged) {
  std::string b = read_file(good_);
  const auto msgs = edit::messages(b);
  const auto& m = edit::find_message(msgs, "/odom", 100);
  b[m.data + m.size / 2] = static_cast<char>(b[m.data + m.size / 2] ^ 0x10);
  const std::string path = dir_ + "/corrupt_byte.mcap";
  write_file(path, b);
  all_tools_refuse(path, "chunk CRC mismatch");
  const auto j = JsonParser::parse(last_line(run({ROBOT_BIN, "info", path, "--json"}).p.out));
  EXPECT_FALSE(j["valid"].b);
  // Without CRCs, a byte that breaks a message's structure is counted as undecodable.
  std::string c = read_file(good_);
  edit::zero_crcs(c);
  edit::put_at<std::uint32_t>(c, m.data + 12, 0xFFFF);  // the frame id's length
  write_file(path, c);
  const auto k = JsonParser::parse(last_line(run({ROBOT_BIN, "info", path, "--json"}).p.out));
  EXPECT_TRUE(k["valid"].b);
  EXPECT_EQ(k["undecodable_messages"].num, 1.0);
}
