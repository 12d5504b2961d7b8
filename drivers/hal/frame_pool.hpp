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
  enum SlotState : std::uint8_t { kFree, kWriting, kReady, kReading };
  struct Slot {
    std::atomic<std::uint8_t> state{kFree};
    std::atomic<std::uint64_t> order{0};  // commit order, for oldest/latest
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

    // Publishes a written frame to consumers. The lease becomes empty.
    void commit() {
      if (!pool_ || pool_->slots_[slot_].state.load() != kWriting) return;
      Slot& s = pool_->slots_[slot_];
      s.order.store(pool_->next_order_.fetch_add(1, std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      s.state.store(kReady, std::memory_order_release);
      pool_ = nullptr;
    }
    // Gives the slot back (an uncommitted write is discarded).
    void release() {
      if (!pool_) return;
      pool_->slots_[slot_].state.store(kFree, std::memory_order_release);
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
    for (std::size_t i = 0; i < slot_count_; ++i)
      if (try_take(i, kFree, kWriting)) return Lease(this, i);
    for (int attempt = 0; attempt < 4; ++attempt) {
      const std::size_t oldest = find_ready(/*latest=*/false);
      if (oldest == kNone) break;
      if (try_take(oldest, kReady, kWriting)) {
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

  bool try_take(std::size_t i, std::uint8_t from, std::uint8_t to) {
    std::uint8_t expected = from;
    return slots_[i].state.compare_exchange_strong(expected, to, std::memory_order_acq_rel);
  }
  std::size_t find_ready(bool latest) const {
    std::size_t best = kNone;
    std::uint64_t best_order = 0;
    for (std::size_t i = 0; i < slot_count_; ++i) {
      if (slots_[i].state.load(std::memory_order_acquire) != kReady) continue;
      const std::uint64_t o = slots_[i].order.load(std::memory_order_relaxed);
      if (best == kNone || (latest ? o > best_order : o < best_order)) {
        best = i;
        best_order = o;
      }
    }
    return best;
  }
  Lease acquire_ready(bool latest) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      const std::size_t i = find_ready(latest);
      if (i == kNone) return {};
      if (try_take(i, kReady, kReading)) return Lease(this, i);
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
