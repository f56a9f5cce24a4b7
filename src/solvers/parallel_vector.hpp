#pragma once
// SUNDIALS' serial vector with its linear combinations (the stage sums, the error estimate and
// the dense output of ARKStep) computed entry by entry, in one pass over the vectors instead of
// the serial operation's one per vector, and shared out over the thread pool of system/
// (src/system/parallel.hpp) on large states. Each entry is computed by the same operations in
// the same order as in N_VLinearCombination_Serial, so the results are the serial vector's, bit
// for bit, on any thread count; share_vector_operations adds the element-wise operations and the
// norm of ARKStep's error test. Internal to the solvers library.

#include <nvector/nvector_serial.h>

namespace flexdyn::solvers::detail {

/// Replaces v's linear combination by the shared one; clones of v inherit it. Call after
/// N_VEnableFusedOps_Serial, which would put the serial one back.
void share_linear_combinations(N_Vector v);

/// The same, and v's element-wise operations (linear sum, scale, abs, inverse, add constant,
/// product, constant: each chunk of entries by the serial operation on a view of it, the bits
/// of the serial vector) and its weighted RMS norm (partial sums over chunks fixed by the
/// length, added in order: the same bits on any thread count, within round-off of the serial
/// norm's).
void share_vector_operations(N_Vector v);

}  // namespace flexdyn::solvers::detail
