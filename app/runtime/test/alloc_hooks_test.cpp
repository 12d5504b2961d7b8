// The counting hooks see every way into the allocator, each call exactly once (a hook that counts
// twice would hide nothing, one that counts zero would let a zero-allocation test pass blind), and
// the aligned entry points keep their C/POSIX error semantics.
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>

#include "app/runtime/alloc_counter.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

namespace {
// The pointer escapes, so the compiler cannot pair an allocation with its free and drop both.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

template <class F>
std::uint64_t allocations_in(F&& f) {
  const std::uint64_t before = runtime::thread_allocations();
  f();
  return runtime::thread_allocations() - before;
}

bool aligned_to(const void* p, std::size_t a) { return reinterpret_cast<std::uintptr_t>(p) % a == 0; }

struct alignas(64) Wide {
  double v[8];
};

// The C allocator is counted only outside sanitizer builds; there a test of it has nothing to check.
#define REQUIRE_MALLOC_COUNTING()                                                                    \
  do {                                                                                               \
    ASSERT_TRUE(runtime::allocation_counting_active());                                              \
    if (!runtime::malloc_counting_active()) {                                                        \
      ASSERT_TRUE(test::kSanitizerOwnsMalloc) << "malloc is not counted outside a sanitizer build";  \
      GTEST_SKIP() << "the sanitizer owns malloc in this build: the C allocator hooks are not linked"; \
    }                                                                                                \
  } while (false)
}  // namespace

TEST(AllocHooks, EveryCAllocatorEntryPointCountsExactlyOnce) {
  REQUIRE_MALLOC_COUNTING();
  void* p = nullptr;
  EXPECT_EQ(allocations_in([&] { p = std::malloc(40); escape(p); }), 1u) << "malloc";
  EXPECT_EQ(allocations_in([&] { p = std::realloc(p, 4000); escape(p); }), 1u) << "realloc";
  EXPECT_EQ(allocations_in([&] { std::free(p); }), 0u) << "free";
  EXPECT_EQ(allocations_in([&] { p = std::realloc(nullptr, 24); escape(p); }), 1u) << "realloc(nullptr)";
  std::free(p);
  EXPECT_EQ(allocations_in([&] { p = std::calloc(4, 16); escape(p); }), 1u) << "calloc";
  std::free(p);

  int rc = -1;
  EXPECT_EQ(allocations_in([&] { rc = posix_memalign(&p, 64, 100); escape(p); }), 1u) << "posix_memalign";
  ASSERT_EQ(rc, 0);
  EXPECT_TRUE(aligned_to(p, 64));
  std::free(p);
  EXPECT_EQ(allocations_in([&] { p = std::aligned_alloc(128, 256); escape(p); }), 1u) << "aligned_alloc";
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(aligned_to(p, 128));
  std::free(p);
  EXPECT_EQ(allocations_in([&] { p = memalign(256, 10); escape(p); }), 1u) << "memalign";
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(aligned_to(p, 256));
  std::free(p);
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  EXPECT_EQ(allocations_in([&] { p = valloc(10); escape(p); }), 1u) << "valloc";
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(aligned_to(p, page));
  std::free(p);
  EXPECT_EQ(allocations_in([&] { p = pvalloc(10); escape(p); }), 1u) << "pvalloc";
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(aligned_to(p, page));
  std::free(p);
}

TEST(AllocHooks, EveryOperatorNewCountsExactlyOnce) {
  // operator new is counted in every build, sanitizers included.
  ASSERT_TRUE(runtime::allocation_counting_active());
  int* i = nullptr;
  int* a = nullptr;
  Wide* w = nullptr;
  Wide* wa = nullptr;
  EXPECT_EQ(allocations_in([&] { i = new int(3); escape(i); }), 1u) << "new";
  EXPECT_EQ(allocations_in([&] { delete i; }), 0u) << "delete";
  EXPECT_EQ(allocations_in([&] { a = new int[7]; escape(a); }), 1u) << "new[]";
  EXPECT_EQ(allocations_in([&] { delete[] a; }), 0u) << "delete[]";
  EXPECT_EQ(allocations_in([&] { w = new Wide; escape(w); }), 1u) << "aligned new";
  EXPECT_TRUE(aligned_to(w, alignof(Wide)));
  EXPECT_EQ(allocations_in([&] { delete w; }), 0u) << "aligned delete";
  EXPECT_EQ(allocations_in([&] { wa = new Wide[3]; escape(wa); }), 1u) << "aligned new[]";
  EXPECT_TRUE(aligned_to(wa, alignof(Wide)));
  delete[] wa;
  EXPECT_EQ(allocations_in([&] { i = new (std::nothrow) int(4); escape(i); }), 1u) << "nothrow new";
  delete i;
}

TEST(AllocHooks, AlignedEntryPointsKeepTheirErrorSemantics) {
  REQUIRE_MALLOC_COUNTING();  // the sanitizers' own versions report bad alignment as an error
  volatile std::size_t huge = std::numeric_limits<std::size_t>::max() - 4096;
  volatile std::size_t zero = 0, three = 3, four = 4;
  int marker = 0;
  void* untouched = &marker;
  void* p = untouched;
  // posix_memalign: a power of two multiple of sizeof(void*), else EINVAL; *out left alone.
  EXPECT_EQ(posix_memalign(&p, three, 16), EINVAL);
  EXPECT_EQ(posix_memalign(&p, sizeof(void*) == 8 ? four : three, 16), EINVAL);
  EXPECT_EQ(posix_memalign(&p, zero, 16), EINVAL);
  EXPECT_EQ(posix_memalign(&p, 24, 16), EINVAL);
  errno = 0;
  EXPECT_EQ(posix_memalign(&p, 64, huge), ENOMEM);
  EXPECT_EQ(errno, 0) << "posix_memalign reports through its return value";
  EXPECT_EQ(p, untouched);
  ASSERT_EQ(posix_memalign(&p, 64, 0), 0);  // size 0: a unique pointer that free() takes
  std::free(p);

  // aligned_alloc: an alignment that is not a power of two fails with EINVAL; a size that is not
  // a multiple of the alignment is fine (C17, DR 460); too much memory is ENOMEM.
  errno = 0;
  EXPECT_EQ(std::aligned_alloc(three, 16), nullptr);
  EXPECT_EQ(errno, EINVAL);
  errno = 0;
  EXPECT_EQ(std::aligned_alloc(zero, 16), nullptr);
  EXPECT_EQ(errno, EINVAL);
  p = std::aligned_alloc(64, 100);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(aligned_to(p, 64));
  std::free(p);
  errno = 0;
  EXPECT_EQ(std::aligned_alloc(64, huge), nullptr);
  EXPECT_EQ(errno, ENOMEM);

  // A failed call is still an allocation attempt and counts.
  EXPECT_EQ(allocations_in([&] { escape(std::aligned_alloc(three, 16)); }), 1u);
}
