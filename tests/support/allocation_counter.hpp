#pragma once
// Counts every call of the global operator new of a program, so that a test or a benchmark can
// check that a call allocates nothing. Only the single-object forms are replaced: the default
// array and nothrow forms call them ([new.delete]). Replacement functions are ordinary, not
// inline, definitions ([replacement.functions]): include this header in one source file of a
// program only.

#include <atomic>
#include <cstdlib>
#include <new>

namespace flexdyn::testing {

/// Calls of the global operator new since the program started.
inline std::atomic<long> g_new_calls{0};

}  // namespace flexdyn::testing

// The replacement pair is malloc/free on both sides; GCC cannot see that through the replaced
// global operators and warns of a mismatch.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  flexdyn::testing::g_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop
