#pragma once
// Eigenvalue problems of the linearized analyses on Spectra's Krylov solvers (shift-and-invert on
// Eigen's sparse factorizations) or, for small problems, Eigen's dense solvers. Internal to
// flexdyn_solvers.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <string>
#include <vector>

namespace flexdyn::solvers::eigen {

using Vector = Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// Below this size a problem is solved densely (all eigenvalues; no Krylov restarts).
inline constexpr int kDenseLimit = 300;

struct SymmetricPairs {
  bool ok = true;
  std::string message;
  std::vector<double> values;  // ascending
  std::vector<Vector> vectors;
  int iterations = 0;
};

/// The `count` eigenvalues of the symmetric a nearest `shift` (below the spectrum: the lowest),
/// with orthonormal eigenvectors, ascending.
SymmetricPairs symmetric_lowest(const SparseMatrix& a, int count, double shift);

struct ComplexPairs {
  bool ok = true;
  std::string message;
  std::vector<std::complex<double>> values;
  std::vector<Eigen::VectorXcd> vectors;  // of the first-order state (y, y')
  int iterations = 0;
};

/// The `count` eigenvalues s nearest the real `shift` of the first-order form of
/// y'' + g y' + a y = 0: z' = [0 I; -a -g] z, z = (y, y'); any order.
ComplexPairs first_order_nearest(const SparseMatrix& a, const SparseMatrix& g, int count,
                                 double shift);

/// The `count` eigenvalues of largest magnitude of k0^-1 k1 (k0 nonsingular), any order.
ComplexPairs largest_of_inverse_product(const SparseMatrix& k0, const SparseMatrix& k1, int count);

}  // namespace flexdyn::solvers::eigen
