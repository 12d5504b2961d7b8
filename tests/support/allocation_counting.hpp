#pragma once
// A test that asserts zero allocations proves something only when every way into the allocator is
// counted. Call ROBOT_CHECK_ALLOCATION_COUNTING(active, counts_malloc) before the first such
// assertion, with the two flags of app/runtime/alloc_counter.hpp (in-process) or of report.json's
// allocation_counting section (robotd runs):
//
// - hooks not linked: the test fails (a zero from a counter nobody increments proves nothing);
// - malloc not counted in a sanitizer build (ASan/TSan own malloc, so alloc_hooks.cpp leaves it to
//   them): the test is marked SKIPPED with the reason and goes on, so its assertions still hold for
//   what is counted (operator new) and a failure still fails it, but a pass is never claimed.
//   ctest reports it as skipped: gtest_discover_tests gives every test the SKIP_REGULAR_EXPRESSION
//   "[  SKIPPED ]", which gtest prints for a skipped test (a skipped test that also failed prints
//   FAILED instead and is a ctest failure);
// - malloc not counted outside a sanitizer build: the test fails (the hooks are broken).
#include <gtest/gtest.h>

namespace robot::test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerOwnsMalloc = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizerOwnsMalloc = true;
#else
inline constexpr bool kSanitizerOwnsMalloc = false;
#endif
#else
inline constexpr bool kSanitizerOwnsMalloc = false;
#endif

namespace detail {
// GTEST_SKIP returns from this helper only: the skip is recorded and the calling test goes on.
inline void mark_skipped_malloc_not_counted() {
  GTEST_SKIP() << "malloc/calloc/realloc/posix_memalign/aligned_alloc/memalign/valloc are not counted in "
                  "this sanitizer build (the sanitizer owns malloc): the zero-allocation assertions cover "
                  "operator new only, so this test is reported as skipped, not passed; the release "
                  "build runs the full proof";
}
}  // namespace detail

}  // namespace robot::test

#define ROBOT_CHECK_ALLOCATION_COUNTING(active, counts_malloc)                                               \
  do {                                                                                                       \
    ASSERT_TRUE(active) << "allocation counting is not active (robot_alloc_hooks not linked): a count of "  \
                           "zero would prove nothing";                                                       \
    if (!(counts_malloc)) {                                                                                  \
      ASSERT_TRUE(::robot::test::kSanitizerOwnsMalloc)                                                       \
          << "malloc is not counted although this is not a sanitizer build: the allocation hooks are broken"; \
      ::robot::test::detail::mark_skipped_malloc_not_counted();                                              \
    }                                                                                                        \
  } while (false)
