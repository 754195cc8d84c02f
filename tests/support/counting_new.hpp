// A counting global operator new for allocation tests: include in exactly one source file of a
// test binary. allocation_count() is the number of operator new calls so far in this process,
// allocation_count_this_thread() those of the calling thread.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// The replacements below pair operator new with malloc and operator delete with free; GCC cannot
// see that pairing through the inlined allocators and warns.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer a library may allocate through the sanitizer's own operator new (seen:
// LLVM inside llvmpipe) and free through the replacement below; both are malloc underneath, so
// the mismatch report is not a fault. Options in ASAN_OPTIONS still apply on top of these.
extern "C" const char* __asan_default_options() { return "alloc_dealloc_mismatch=0"; }
#endif

namespace ersa::test {
inline std::atomic<long> g_allocations{0};
inline thread_local long t_allocations = 0;  // of the calling thread only (not a library's workers)
inline long allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
inline long allocation_count_this_thread() { return t_allocations; }
}  // namespace ersa::test

void* operator new(std::size_t n) {
  ersa::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++ersa::test::t_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  ersa::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++ersa::test::t_allocations;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
