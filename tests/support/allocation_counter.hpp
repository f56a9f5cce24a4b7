#pragma once
// Counts every call of the global operator new of a program, so that a test or a benchmark can
// check that a call allocates nothing. The single-object forms count and allocate; the array
// and nothrow forms call them, as the library's defaults do ([new.delete]). They are replaced
// all the same because AddressSanitizer supplies defaults of its own that do not call the
// replaced forms: an allocation by its nothrow new (std::stable_sort's buffer) freed by the
// delete here is reported as an alloc-dealloc mismatch. The aligned forms are left alone (none
// is replaced, so they match among themselves). Replacement functions are ordinary, not inline,
// definitions ([replacement.functions]): include this header in one source file of a program
// only.

#include <cstdlib>
#include <new>

#include "allocation_count.hpp"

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
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return ::operator new(n, std::nothrow);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  ::operator delete(p);
}
void operator delete[](void* p) noexcept {
  ::operator delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  ::operator delete(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  ::operator delete(p);
}
#pragma GCC diagnostic pop
