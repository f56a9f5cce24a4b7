// The dense LU linear solver of the implicit integrator's Newton systems
// (src/solvers/dense_lu_solver.hpp): solutions of nonsymmetric systems to round-off, a singular or
// non-finite matrix refused as recoverable, and a changed matrix factored anew while the same
// matrix keeps its factors.

#include "../../src/solvers/dense_lu_solver.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <limits>
#include <random>

namespace flexdyn::solvers::detail {
namespace {

class DenseLuSolver : public ::testing::Test {
 protected:
  static constexpr sunindextype kSize = 37;
  void SetUp() override {
    SUNContext_Create(nullptr, &ctx_);
    a_ = SUNDenseMatrix(kSize, kSize, ctx_);
    x_ = N_VNew_Serial(kSize, ctx_);
    b_ = N_VNew_Serial(kSize, ctx_);
    solver_ = make_dense_lu_solver(ctx_, kSize);
    ASSERT_NE(solver_, nullptr);
    ASSERT_EQ(SUNLinSolInitialize(solver_), SUNLS_SUCCESS);
  }
  void TearDown() override {
    SUNLinSolFree(solver_);
    N_VDestroy(x_);
    N_VDestroy(b_);
    SUNMatDestroy(a_);
    SUNContext_Free(&ctx_);
  }
  /// A nonsymmetric matrix that needs pivoting (small diagonal), entries of order 1.
  void fill_random(unsigned seed) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (sunindextype j = 0; j < kSize; ++j)
      for (sunindextype i = 0; i < kSize; ++i)
        SM_ELEMENT_D(a_, i, j) = (i == j ? 1e-3 : 1.0) * u(gen);
    double* b = N_VGetArrayPointer(b_);
    for (sunindextype i = 0; i < kSize; ++i) b[i] = u(gen);
  }
  /// |A x - b| / (|A| |x|), the backward error of the solve.
  double backward_error() const {
    const double* x = N_VGetArrayPointer(x_);
    const double* b = N_VGetArrayPointer(b_);
    double residual = 0.0, a_norm = 0.0, x_norm = 0.0;
    for (sunindextype i = 0; i < kSize; ++i) {
      double r = -b[i];
      for (sunindextype j = 0; j < kSize; ++j) {
        r += SM_ELEMENT_D(a_, i, j) * x[j];
        a_norm = std::max(a_norm, std::abs(SM_ELEMENT_D(a_, i, j)));
      }
      residual = std::max(residual, std::abs(r));
      x_norm = std::max(x_norm, std::abs(x[i]));
    }
    return residual / (kSize * a_norm * x_norm);
  }
  SUNContext ctx_ = nullptr;
  SUNMatrix a_ = nullptr;
  N_Vector x_ = nullptr, b_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
};

TEST_F(DenseLuSolver, SolvesNonsymmetricSystemsToRoundOff) {
  EXPECT_EQ(SUNLinSolGetType(solver_), SUNLINEARSOLVER_DIRECT);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    fill_random(seed);
    ASSERT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolSolve(solver_, a_, x_, b_, 0.0), SUNLS_SUCCESS);
    // partial pivoting is backward stable: a few eps (without pivoting the 1e-3 diagonal
    // would lose three digits)
    EXPECT_LT(backward_error(), 20 * std::numeric_limits<double>::epsilon()) << seed;
  }
}

TEST_F(DenseLuSolver, ChangedMatrixIsFactoredAnewSameMatrixKeepsItsFactors) {
  fill_random(7);
  ASSERT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_SUCCESS);
  // the same entries again: the factors serve (the solve is that of this matrix)
  ASSERT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(solver_, a_, x_, b_, 0.0), SUNLS_SUCCESS);
  EXPECT_LT(backward_error(), 20 * std::numeric_limits<double>::epsilon());
  // one entry changed by one unit in the last place: factored again, so the solve is that of
  // the changed matrix (a kept factor would leave a residual of the entry's change times x)
  SM_ELEMENT_D(a_, 3, 5) = std::nextafter(SM_ELEMENT_D(a_, 3, 5), 2.0) + 0.5;
  ASSERT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(solver_, a_, x_, b_, 0.0), SUNLS_SUCCESS);
  EXPECT_LT(backward_error(), 20 * std::numeric_limits<double>::epsilon());
}

TEST_F(DenseLuSolver, SingularOrNonFiniteMatrixIsARecoverableFailure) {
  fill_random(11);
  for (sunindextype i = 0; i < kSize; ++i) SM_ELEMENT_D(a_, i, 4) = 0.0;  // a zero column
  EXPECT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(solver_), SUNLS_LUFACT_FAIL);
  fill_random(11);
  SM_ELEMENT_D(a_, 2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_LUFACT_FAIL);
  // and a good matrix afterwards is factored (no stale "same matrix" after a failure)
  fill_random(11);
  ASSERT_EQ(SUNLinSolSetup(solver_, a_), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(solver_, a_, x_, b_, 0.0), SUNLS_SUCCESS);
  EXPECT_LT(backward_error(), 20 * std::numeric_limits<double>::epsilon());
}

}  // namespace
}  // namespace flexdyn::solvers::detail
