#pragma once
// Threads of the element and node loops (README, "Command line": --threads): the loops of system/
// run on thread_count() threads once a model is large enough to gain from them. Every element and
// node writes only its own entries and the sums over elements are taken node by node in element
// order, the order of a serial loop, so every result has the same bits for any thread count.

#include <string>

namespace flexdyn::system {

/// Threads the loops of the calling thread's analyses use: as set, else available_cores().
int thread_count();

/// Sets the threads for analyses run from the calling thread (the calling thread and
/// threads - 1 workers it keeps); 1 <= threads <= 1024, else std::invalid_argument. More than
/// the machine's cores only oversubscribes it.
void set_thread_count(int threads);

/// The cores this process may run on: the default thread count.
int available_cores();

/// A thread count from text (the command line's --threads, FLEXDYN_THREADS): a positive decimal
/// integer, else std::invalid_argument saying what was expected and naming `source`.
int parse_thread_count(const std::string& text, const std::string& source);

}  // namespace flexdyn::system
