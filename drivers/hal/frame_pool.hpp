#pragma once
// Fixed-capacity pool of frame buffers with explicit ownership. A producer writes into a slot and
// commits it; consumers take committed slots and give them back by dropping the lease. When every
// slot is full the producer reclaims the oldest committed (unread) frame: drop-oldest, counted, so a
// slow consumer never turns into seconds of latency. Lock-free (one CAS per state change).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

#include "drivers/hal/status.hpp"

namespace robot::hal {

template <typename Meta>
class FramePool {
  // State and commit order share one atomic word, so a CAS that takes "the oldest ready frame"
  // fails if that slot was reclaimed and recommitted in between (no ABA).
  enum SlotState : std::uint64_t { kFree = 0, kWriting = 1, kReady = 2, kReading = 3 };
  static constexpr std::uint64_t kStateMask = 0x3;
  static std::uint64_t word(std::uint64_t order, SlotState st) { return (order << 2) | st; }
  static SlotState state_of(std::uint64_t w) { return static_cast<SlotState>(w & kStateMask); }
  static std::uint64_t order_of(std::uint64_t w) { return w >> 2; }

  struct Slot {
    std::atomic<std::uint64_t> word{0};
    Meta meta{};
    std::uint8_t* bytes = nullptr;
  };

 public:
  class Lease {
   public:
    Lease() = default;
    Lease(Lease&& o) noexcept : pool_(std::exchange(o.pool_, nullptr)), slot_(o.slot_) {}
    Lease& operator=(Lease&& o) noexcept {
      if (this != &o) {
        release();
        pool_ = std::exchange(o.pool_, nullptr);
        slot_ = o.slot_;
      }
      return *this;
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { release(); }

    bool valid() const { return pool_ != nullptr; }
    Meta& meta() const { return pool_->slots_[slot_].meta; }
    std::uint8_t* bytes() const { return pool_->slots_[slot_].bytes; }
    std::size_t size_bytes() const { return pool_->bytes_per_slot_; }

    // Publishes a written frame to consumers. The lease becomes empty. (On a read lease: release.)
    void commit() {
      if (!pool_) return;
      Slot& s = pool_->slots_[slot_];
      if (state_of(s.word.load(std::memory_order_relaxed)) != kWriting) {
        release();
        return;
      }
      const std::uint64_t order = pool_->next_order_.fetch_add(1, std::memory_order_relaxed) + 1;
      s.word.store(word(order, kReady), std::memory_order_release);
      pool_ = nullptr;
    }
    // Gives the slot back (an uncommitted write is discarded).
    void release() {
      if (!pool_) return;
      pool_->slots_[slot_].word.store(word(0, kFree), std::memory_order_release);
      pool_ = nullptr;
    }

   private:
    friend class FramePool;
    Lease(FramePool* p, std::size_t s) : pool_(p), slot_(s) {}
    FramePool* pool_ = nullptr;
    std::size_t slot_ = 0;
  };

  FramePool() = default;
  FramePool(const FramePool&) = delete;
  FramePool& operator=(const FramePool&) = delete;

  // Allocates and touches all storage up front (no page faults later). Not real-time.
  Status configure(std::size_t slot_count, std::size_t bytes_per_slot) {
    if (slot_count < 2 || bytes_per_slot == 0) return Status::InvalidArgument;
    slots_ = std::make_unique<Slot[]>(slot_count);
    storage_ = std::make_unique<std::uint8_t[]>(slot_count * bytes_per_slot);  // value-initialised: touched
    for (std::size_t i = 0; i < slot_count; ++i) slots_[i].bytes = storage_.get() + i * bytes_per_slot;
    slot_count_ = slot_count;
    bytes_per_slot_ = bytes_per_slot;
    return Status::Ok;
  }

  // A slot to write into: a free one, else the oldest unread frame (counted as dropped).
  // Invalid only when every slot is being written or read.
  Lease acquire_for_write() {
    for (std::size_t i = 0; i < slot_count_; ++i) {
      std::uint64_t expected = word(0, kFree);
      if (slots_[i].word.compare_exchange_strong(expected, word(0, kWriting), std::memory_order_acq_rel))
        return Lease(this, i);
    }
    for (int attempt = 0; attempt < 8; ++attempt) {
      std::uint64_t seen = 0;
      const std::size_t oldest = find_ready(/*latest=*/false, seen);
      if (oldest == kNone) break;
      if (slots_[oldest].word.compare_exchange_strong(seen, word(0, kWriting), std::memory_order_acq_rel)) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return Lease(this, oldest);
      }
    }
    exhausted_.fetch_add(1, std::memory_order_relaxed);
    return {};
  }

  // The oldest committed frame (FIFO consumers), or an invalid lease.
  Lease acquire_oldest() { return acquire_ready(false); }
  // The newest committed frame; older ones stay for others or get reclaimed.
  Lease acquire_latest() { return acquire_ready(true); }

  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t exhausted() const { return exhausted_.load(std::memory_order_relaxed); }
  std::size_t slot_count() const { return slot_count_; }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  std::size_t find_ready(bool latest, std::uint64_t& seen_word) const {
    std::size_t best = kNone;
    for (std::size_t i = 0; i < slot_count_; ++i) {
      const std::uint64_t w = slots_[i].word.load(std::memory_order_acquire);
      if (state_of(w) != kReady) continue;
      if (best == kNone || (latest ? order_of(w) > order_of(seen_word) : order_of(w) < order_of(seen_word))) {
        best = i;
        seen_word = w;
      }
    }
    return best;
  }
  Lease acquire_ready(bool latest) {
    for (int attempt = 0; attempt < 16; ++attempt) {
      std::uint64_t seen = 0;
      const std::size_t i = find_ready(latest, seen);
      if (i == kNone) return {};
      if (!slots_[i].word.compare_exchange_strong(seen, word(order_of(seen), kReading), std::memory_order_acq_rel))
        continue;
      // The scan is not atomic: a slot scanned while still being written may have been committed
      // before the one we took. Oldest-first consumers must never go back in time, so check again.
      if (!latest) {
        std::uint64_t older = 0;
        const std::size_t j = find_ready(false, older);
        if (j != kNone && order_of(older) < order_of(seen)) {
          slots_[i].word.store(word(order_of(seen), kReady), std::memory_order_release);
          continue;
        }
      }
      return Lease(this, i);
    }
    return {};
  }

  std::unique_ptr<Slot[]> slots_;
  std::unique_ptr<std::uint8_t[]> storage_;
  std::size_t slot_count_ = 0;
  std::size_t bytes_per_slot_ = 0;
  std::atomic<std::uint64_t> next_order_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> exhausted_{0};
};

}  // namespace robot::hal
