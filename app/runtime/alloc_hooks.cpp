// Global allocation hooks that count every allocation. Linked as an object library so the
// replacements are always taken, never dropped by the static linker.
//
// Outside sanitizer builds every way into glibc's allocator is replaced: malloc, calloc, realloc,
// posix_memalign, aligned_alloc, memalign, valloc, pvalloc (glibc's list of functions a malloc
// replacement must or may provide), and operator new in every form. A family left out would let
// code allocate past the "zero allocations after warm-up" tests unseen.
#include <cerrno>
#include <cstdlib>
#include <new>

#include "app/runtime/alloc_counter_state.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ROBOT_HOOK_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ROBOT_HOOK_MALLOC 0
#endif
#endif
#ifndef ROBOT_HOOK_MALLOC
#define ROBOT_HOOK_MALLOC 1
#endif

namespace rd = robot::runtime::detail;

#if ROBOT_HOOK_MALLOC
// glibc exports its allocator under these names, so the hooks can forward without dlsym.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  rd::count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  rd::count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  rd::count_allocation();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  rd::count_allocation();
  return __libc_memalign(alignment, n);
}
void* valloc(std::size_t n) {
  rd::count_allocation();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  rd::count_allocation();
  return __libc_pvalloc(n);
}
// POSIX: the alignment must be a power of two multiple of sizeof(void*), else EINVAL; ENOMEM when
// the memory is not there; *out is left alone on failure and errno is not the channel.
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  rd::count_allocation();
  if (alignment == 0 || alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  const int saved_errno = errno;
  void* p = __libc_memalign(alignment, n);
  errno = saved_errno;
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
// C17 (DR 460) and glibc 2.38: an alignment that is not a power of two fails with EINVAL (glibc
// 2.36's memalign alias would round it up instead); the size need not be a multiple of it.
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  rd::count_allocation();
  if (alignment == 0 || (alignment & (alignment - 1)) != 0) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, n);  // sets ENOMEM itself
}
void free(void* p) { __libc_free(p); }
}
#define ROBOT_RAW_ALLOC(n) __libc_malloc(n)
#define ROBOT_RAW_ALIGNED(a, n) __libc_memalign(a, n)
#define ROBOT_RAW_FREE(p) __libc_free(p)
#else
#define ROBOT_RAW_ALLOC(n) std::malloc(n)
#define ROBOT_RAW_ALIGNED(a, n) std::aligned_alloc(a, ((n) + (a) - 1) / (a) * (a))
#define ROBOT_RAW_FREE(p) std::free(p)
#endif

namespace {
struct MarkLinked {
  MarkLinked() {
    rd::g_hooks_linked.store(true);
    rd::g_malloc_hooked.store(ROBOT_HOOK_MALLOC != 0);
  }
} mark_linked;

void* counted_new(std::size_t n) {
  rd::count_allocation();
  if (n == 0) n = 1;
  void* p = ROBOT_RAW_ALLOC(n);
  if (!p) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t n, std::align_val_t al) {
  rd::count_allocation();
  if (n == 0) n = 1;
  void* p = ROBOT_RAW_ALIGNED(static_cast<std::size_t>(al), n);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t al) { return counted_new_aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return counted_new_aligned(n, al); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  try { return counted_new_aligned(n, al); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  try { return counted_new_aligned(n, al); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { ROBOT_RAW_FREE(p); }
void operator delete[](void* p) noexcept { ROBOT_RAW_FREE(p); }
void operator delete(void* p, std::size_t) noexcept { ROBOT_RAW_FREE(p); }
void operator delete[](void* p, std::size_t) noexcept { ROBOT_RAW_FREE(p); }
void operator delete(void* p, std::align_val_t) noexcept { ROBOT_RAW_FREE(p); }
void operator delete[](void* p, std::align_val_t) noexcept { ROBOT_RAW_FREE(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { ROBOT_RAW_FREE(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { ROBOT_RAW_FREE(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { ROBOT_RAW_FREE(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { ROBOT_RAW_FREE(p); }
