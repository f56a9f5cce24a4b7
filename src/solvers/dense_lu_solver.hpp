#pragma once
// A SUNDIALS linear solver for SUNDIALS' dense matrix by Eigen's LU with partial pivoting, for
// the implicit integrator's Newton systems (I - h gamma J) x = b on the models whose Jacobian is
// dense (joints:
// the multipliers couple every node of a closed loop). SUNDIALS' own dense solver
// (SUNDlsMat_denseGETRF/GETRS) factors and solves column by column with scalar loops; Eigen's
// blocked factorization and vectorized triangular solves take 0.53 ms and 8.7 us for a
// 217-entry state where SUNDIALS' take 4.5 ms and 70 us (docs/performance.md). Single-threaded
// (Eigen without OpenMP): the same bits on any thread count. Internal to the solvers library.

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace flexdyn::solvers::detail {

/// A direct linear solver for SUNDenseMatrix of size n: setup factors A (a singular or
/// non-finite factor is SUNLS_LUFACT_FAIL: the integrator tries a new Jacobian or stops), solve
/// gives x = A^-1 b. Free it with SUNLinSolFree.
SUNLinearSolver make_dense_lu_solver(SUNContext ctx, sunindextype n);

}  // namespace flexdyn::solvers::detail
