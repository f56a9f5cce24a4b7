#pragma once
// The loops of system/ over elements and nodes, on the calling thread's thread count
// (system/threads.hpp) when there are enough items to pay for it, else serially. The body is
// the same either way and writes only the entries of its own index, so what a loop computes
// does not depend on how its indices are shared out, nor on the thread count.

#include <algorithm>

#include "flexdyn/system/threads.hpp"

namespace flexdyn::system::parallel {

/// How a loop is shared out: serially below `min_count` items (handing out work costs about a
/// microsecond, waking a sleeping thread tens), else one contiguous part per thread, claimed in
/// chunks of `chunk` indices: each thread its own part first, then what is left of the others',
/// so that a thread the system does not schedule delays nobody and, on a quiet machine, each
/// thread keeps the same indices from loop to loop (and their data in its core's cache). Chunks
/// of some tens of microseconds of work.
/// Measured in docs/performance.md ("Threads").
struct Grain {
  int min_count;
  int chunk;
};
inline constexpr Grain kElementForces{400, 128};  // internal forces: ~0.15 us per element
inline constexpr Grain kElementTangents{16, 8};   // element tangents: ~3 us per element
inline constexpr Grain kNodes{400, 256};          // node loops: tens of ns per node
inline constexpr Grain kNodeBlocks{2, 1};         // blocks of some hundred nodes

/// task(context, begin, end) for every chunk [begin, end) of [0, count), on the calling thread
/// and its pool of thread_count() - 1 workers (created on first use, kept by the calling thread).
using Task = void (*)(const void* context, int begin, int end);
void run_chunks(int count, int chunk, Task task, const void* context);

/// body(i) for i in [0, count). Bodies must not throw.
template <class Body>
void for_each(int count, Grain grain, const Body& body) {
  if (count < grain.min_count || thread_count() == 1) {
    for (int i = 0; i < count; ++i) body(i);
    return;
  }
  run_chunks(
      count, std::max(grain.chunk, 1),
      [](const void* context, int begin, int end) {
        const Body& b = *static_cast<const Body*>(context);
        for (int i = begin; i < end; ++i) b(i);
      },
      &body);
}

}  // namespace flexdyn::system::parallel
