#pragma once
// The counter of tests/support/allocation_counter.hpp, for the other source files of a program
// whose one file includes that header (which replaces the global operator new).

#include <atomic>

namespace flexdyn::testing {

/// Calls of the global operator new since the program started.
inline std::atomic<long> g_new_calls{0};

}  // namespace flexdyn::testing
