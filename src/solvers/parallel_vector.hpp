#pragma once
// SUNDIALS' serial vector with its linear combinations (the stage sums, the error estimate and
// the dense output of ARKStep) computed entry by entry, in one pass over the vectors instead of
// the serial operation's one per vector, and shared out over the thread pool of system/
// (src/system/parallel.hpp) on large states. Each entry is computed by the same operations in
// the same order as in N_VLinearCombination_Serial, so the results are the serial vector's, bit
// for bit, on any thread count. The reductions (norms) stay serial: the order of their sums
// would depend on the sharing. Internal to the solvers library.

#include <nvector/nvector_serial.h>

namespace flexdyn::solvers::detail {

/// Replaces v's linear combination by the shared one; clones of v inherit it. Call after
/// N_VEnableFusedOps_Serial, which would put the serial one back.
void share_linear_combinations(N_Vector v);

}  // namespace flexdyn::solvers::detail
