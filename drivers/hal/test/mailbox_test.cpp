#include "drivers/hal/mailbox.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

using robot::hal::Mailbox;

namespace {
struct Record {
  std::uint64_t seq = 0;
  std::uint64_t copy[7] = {};  // all equal to seq when the record is whole
};
}  // namespace

TEST(Mailbox, KeepsTheLastValueOnAMiss) {
  Mailbox<int> m;
  int v = -1;
  EXPECT_FALSE(m.read(v));
  EXPECT_EQ(v, -1);  // nothing published: untouched
  m.publish(1);
  m.publish(2);
  EXPECT_TRUE(m.read(v));
  EXPECT_EQ(v, 2);  // only the newest
  v = 0;
  EXPECT_FALSE(m.read(v));
  EXPECT_EQ(v, 2);  // no news: the last value again
}

TEST(Mailbox, ReaderNeverSeesATornOrOlderRecord) {
  Mailbox<Record> m;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= 300000; ++i) {
      Record r;
      r.seq = i;
      for (auto& c : r.copy) c = i;
      m.publish(r);
    }
    done = true;
  });
  std::uint64_t last = 0, fresh = 0;
  Record r;
  for (;;) {
    const bool finished = done.load();  // read first: after that, the newest value is the last one
    if (m.read(r)) {
      ++fresh;
      for (auto c : r.copy) ASSERT_EQ(c, r.seq);
      ASSERT_GT(r.seq, last);
      last = r.seq;
    }
    if (finished && last == 300000u) break;
  }
  writer.join();
  EXPECT_GT(fresh, 0u);
}
