#include "drivers/hal/frame_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "drivers/hal/image_frame.hpp"

using robot::hal::FramePool;
using robot::hal::ImageFrame;
using robot::hal::Status;

TEST(FramePool, RejectsNonsenseSizes) {
  FramePool<ImageFrame> p;
  EXPECT_EQ(p.configure(1, 100), Status::InvalidArgument);
  EXPECT_EQ(p.configure(3, 0), Status::InvalidArgument);
}

TEST(FramePool, HandsFramesOverInOrder) {
  FramePool<ImageFrame> p;
  ASSERT_EQ(p.configure(3, 64), Status::Ok);
  for (std::uint32_t i = 1; i <= 2; ++i) {
    auto w = p.acquire_for_write();
    ASSERT_TRUE(w.valid());
    w.meta().sequence = i;
    w.bytes()[0] = static_cast<std::uint8_t>(i);
    w.commit();
    EXPECT_FALSE(w.valid());
  }
  auto r1 = p.acquire_oldest();
  ASSERT_TRUE(r1.valid());
  EXPECT_EQ(r1.meta().sequence, 1u);
  EXPECT_EQ(r1.bytes()[0], 1);
  auto r2 = p.acquire_oldest();
  EXPECT_EQ(r2.meta().sequence, 2u);
  EXPECT_FALSE(p.acquire_oldest().valid());
  EXPECT_EQ(p.dropped(), 0u);
}

TEST(FramePool, DropsTheOldestWhenFullAndCountsIt) {
  FramePool<ImageFrame> p;
  ASSERT_EQ(p.configure(2, 16), Status::Ok);
  for (std::uint32_t i = 1; i <= 5; ++i) {
    auto w = p.acquire_for_write();
    ASSERT_TRUE(w.valid());
    w.meta().sequence = i;
    w.commit();
  }
  EXPECT_EQ(p.dropped(), 3u);
  auto a = p.acquire_oldest();
  auto b = p.acquire_oldest();
  EXPECT_EQ(a.meta().sequence, 4u);
  EXPECT_EQ(b.meta().sequence, 5u);
}

TEST(FramePool, NeverReclaimsAFrameBeingRead) {
  FramePool<ImageFrame> p;
  ASSERT_EQ(p.configure(2, 16), Status::Ok);
  { auto w = p.acquire_for_write(); w.meta().sequence = 1; w.commit(); }
  { auto w = p.acquire_for_write(); w.meta().sequence = 2; w.commit(); }
  auto held = p.acquire_oldest();  // seq 1, held by a slow consumer
  auto w = p.acquire_for_write();  // must reclaim seq 2, not the held one
  ASSERT_TRUE(w.valid());
  EXPECT_EQ(held.meta().sequence, 1u);
  auto w2 = p.acquire_for_write();  // everything is either written or read now
  EXPECT_FALSE(w2.valid());
  EXPECT_EQ(p.exhausted(), 1u);
  held.release();
  EXPECT_TRUE(p.acquire_for_write().valid());
}

TEST(FramePool, LatestSkipsAhead) {
  FramePool<ImageFrame> p;
  ASSERT_EQ(p.configure(4, 8), Status::Ok);
  for (std::uint32_t i = 1; i <= 3; ++i) { auto w = p.acquire_for_write(); w.meta().sequence = i; w.commit(); }
  EXPECT_EQ(p.acquire_latest().meta().sequence, 3u);
}

TEST(FramePool, ConcurrentProducerAndConsumerKeepFramesWhole) {
  FramePool<ImageFrame> p;
  ASSERT_EQ(p.configure(4, 256), Status::Ok);
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint32_t i = 1; i <= 20000; ++i) {
      auto w = p.acquire_for_write();
      if (!w.valid()) continue;
      w.meta().sequence = i;
      for (std::size_t k = 0; k < w.size_bytes(); ++k) w.bytes()[k] = static_cast<std::uint8_t>(i);
      w.commit();
    }
    done = true;
  });
  std::uint32_t last = 0;
  std::uint64_t seen = 0, torn = 0, backwards = 0;
  for (;;) {
    const bool finished = done.load();  // read before trying: an empty pool after that is really empty
    auto r = p.acquire_oldest();
    if (!r.valid()) {
      if (finished) break;
      continue;
    }
    ++seen;
    const auto tag = static_cast<std::uint8_t>(r.meta().sequence);
    for (std::size_t k = 0; k < r.size_bytes(); ++k) torn += r.bytes()[k] != tag;
    if (r.meta().sequence <= last) {  // oldest-first never goes back in time
      ++backwards;
      std::printf("backwards: %u after %u\n", r.meta().sequence, last);
    }
    last = r.meta().sequence;
  }
  producer.join();
  EXPECT_GT(seen, 0u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
}
