#include "dense_lu_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>

namespace flexdyn::solvers::detail {

namespace {

struct DenseLu {
  explicit DenseLu(sunindextype n) : lu(static_cast<Eigen::Index>(n)) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::MatrixXd factored;  // the matrix lu holds the factors of (empty: none)
  sunindextype last_flag = 0;
};

DenseLu& content(SUNLinearSolver s) {
  return *static_cast<DenseLu*>(s->content);
}

SUNLinearSolver_Type type(SUNLinearSolver) {
  return SUNLINEARSOLVER_DIRECT;
}

SUNLinearSolver_ID id(SUNLinearSolver) {
  return SUNLINEARSOLVER_CUSTOM;
}

int initialize(SUNLinearSolver s) {
  content(s).last_flag = 0;
  return SUNLS_SUCCESS;
}

/// U's diagonal, finite and nonzero: the factor can be used.
bool usable(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  const auto d = lu.matrixLU().diagonal();
  for (Eigen::Index k = 0; k < d.size(); ++k)
    if (!(std::isfinite(d(k)) && d(k) != 0.0)) return false;
  return true;
}

int setup(SUNLinearSolver s, SUNMatrix a) {
  DenseLu& c = content(s);
  const Eigen::Index n = SUNDenseMatrix_Rows(a);
  // SUNDIALS' dense matrix is column-major with leading dimension n, as Eigen's
  const Eigen::Map<const Eigen::MatrixXd> matrix(SUNDenseMatrix_Data(a), n, n);
  // the same matrix again (a caller that sets up without a change of J or h): the factors serve
  if (c.last_flag == SUNLS_SUCCESS && c.factored.rows() == n &&
      std::memcmp(c.factored.data(), matrix.data(), sizeof(double) * n * n) == 0)
    return SUNLS_SUCCESS;
  c.factored = matrix;
  c.lu.compute(c.factored);
  c.last_flag = usable(c.lu) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  if (c.last_flag != SUNLS_SUCCESS) c.factored.resize(0, 0);
  return static_cast<int>(c.last_flag);
}

int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  DenseLu& c = content(s);
  const Eigen::Index n = N_VGetLength(b);
  Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), n);
  xv = c.lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), n));
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver s) {
  return content(s).last_flag;
}

int free_solver(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<DenseLu*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_dense_lu_solver(SUNContext ctx, sunindextype n) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  s->ops->gettype = type;
  s->ops->getid = id;
  s->ops->initialize = initialize;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->lastflag = last_flag;
  s->ops->free = free_solver;
  s->content = new DenseLu(n);
  return s;
}

}  // namespace flexdyn::solvers::detail
