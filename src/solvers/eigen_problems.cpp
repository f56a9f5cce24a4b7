#include "eigen_problems.hpp"

#include <Spectra/GenEigsRealShiftSolver.h>
#include <Spectra/GenEigsSolver.h>
#include <Spectra/SymEigsShiftSolver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <memory>

namespace flexdyn::solvers::eigen {

namespace {

using Dense = Eigen::MatrixXd;

/// Krylov subspace size: at least twice the wanted count plus one, and 20 more than it.
int subspace_size(int wanted, int n) {
  return std::min(n, std::max(2 * wanted + 1, wanted + 20));
}

/// Restarts of the implicitly restarted Lanczos / Arnoldi iteration before giving up.
constexpr int kMaxRestarts = 1000;
/// Spectra's convergence test: residual of a Ritz pair below this times its Ritz value.
constexpr double kRitzTolerance = 1.0e-10;

/// Factors a square sparse matrix: LDL^T (symmetric input) with a fallback to LU when a pivot
/// vanishes; solve() applies the inverse.
class SparseFactor {
 public:
  bool factor(const SparseMatrix& m, bool symmetric) {
    if (symmetric) {
      ldlt_ = std::make_unique<Eigen::SimplicialLDLT<SparseMatrix>>(m);
      if (ldlt_->info() == Eigen::Success) return true;
      ldlt_.reset();
    }
    lu_ = std::make_unique<Eigen::SparseLU<SparseMatrix>>();
    lu_->analyzePattern(m);
    lu_->factorize(m);
    return lu_->info() == Eigen::Success;
  }
  Vector solve(const Vector& b) const { return ldlt_ ? ldlt_->solve(b) : Vector(lu_->solve(b)); }

 private:
  std::unique_ptr<Eigen::SimplicialLDLT<SparseMatrix>> ldlt_;
  std::unique_ptr<Eigen::SparseLU<SparseMatrix>> lu_;
};

SparseMatrix identity(int n) {
  SparseMatrix i(n, n);
  i.setIdentity();
  return i;
}

/// (a - sigma I)^-1 for Spectra's symmetric shift-and-invert mode.
class SymmetricShiftSolve {
 public:
  using Scalar = double;
  explicit SymmetricShiftSolve(const SparseMatrix& a) : a_(a) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) {
    const SparseMatrix shifted = a_ - sigma * identity(static_cast<int>(a_.rows()));
    ok_ = factor_.factor(shifted, true);
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Vector>(y, a_.rows()) = factor_.solve(Eigen::Map<const Vector>(x, a_.rows()));
  }
  bool ok() const { return ok_; }

 private:
  const SparseMatrix& a_;
  SparseFactor factor_;
  bool ok_ = false;
};

/// (B - sigma I)^-1 of B = [0 I; -a -g], from one factorization of the n x n matrix
/// a + sigma g + sigma^2 I: (B - sigma I) x = b gives x2 = b1 + sigma x1 and
/// (a + sigma g + sigma^2 I) x1 = -b2 - (g + sigma I) b1.
class FirstOrderShiftSolve {
 public:
  using Scalar = double;
  FirstOrderShiftSolve(const SparseMatrix& a, const SparseMatrix& g) : a_(a), g_(g) {}
  Eigen::Index rows() const { return 2 * a_.rows(); }
  Eigen::Index cols() const { return 2 * a_.rows(); }
  void set_shift(double sigma) {
    sigma_ = sigma;
    const int n = static_cast<int>(a_.rows());
    const SparseMatrix m = a_ + sigma * g_ + sigma * sigma * identity(n);
    ok_ = factor_.factor(m, false);
  }
  void perform_op(const double* x, double* y) const {
    const Eigen::Index n = a_.rows();
    const Eigen::Map<const Vector> b1(x, n), b2(x + n, n);
    const Vector rhs = -b2 - g_ * b1 - sigma_ * b1;
    const Vector x1 = factor_.solve(rhs);
    Eigen::Map<Vector>(y, n) = x1;
    Eigen::Map<Vector>(y + n, n) = b1 + sigma_ * x1;
  }
  bool ok() const { return ok_; }

 private:
  const SparseMatrix& a_;
  const SparseMatrix& g_;
  SparseFactor factor_;
  double sigma_ = 0.0;
  bool ok_ = false;
};

/// x -> k0^-1 k1 x.
class InverseProduct {
 public:
  using Scalar = double;
  InverseProduct(const SparseMatrix& k0, const SparseMatrix& k1) : k1_(k1) {
    ok_ = factor_.factor(k0, false);
  }
  Eigen::Index rows() const { return k1_.rows(); }
  Eigen::Index cols() const { return k1_.cols(); }
  void perform_op(const double* x, double* y) const {
    const Eigen::Index n = k1_.rows();
    Eigen::Map<Vector>(y, n) = factor_.solve(k1_ * Eigen::Map<const Vector>(x, n));
  }
  bool ok() const { return ok_; }

 private:
  const SparseMatrix& k1_;
  SparseFactor factor_;
  bool ok_ = false;
};

const char* info_text(Spectra::CompInfo info) {
  switch (info) {
    case Spectra::CompInfo::Successful:
      return "converged";
    case Spectra::CompInfo::NotComputed:
      return "not computed";
    case Spectra::CompInfo::NotConverging:
      return "not converging";
    case Spectra::CompInfo::NumericalIssue:
      return "numerical issue";
  }
  return "unknown";
}

/// Runs a Spectra solver (Lanczos or Arnoldi, named by `method`) to the `nev` eigenvalues of
/// largest magnitude of its operator, sorted by `sorting`, and collects them with their vectors
/// into `out`, or why it failed.
template <class Solver, class Pairs>
void run_krylov(Solver& eigs, Spectra::SortRule sorting, const char* method, Pairs& out) {
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, kMaxRestarts, kRitzTolerance, sorting);
  out.iterations = static_cast<int>(eigs.num_iterations());
  if (eigs.info() != Spectra::CompInfo::Successful) {
    out.ok = false;
    out.message = std::string("the ") + method + " eigensolver: " + info_text(eigs.info());
    return;
  }
  const auto values = eigs.eigenvalues();
  const auto vectors = eigs.eigenvectors();
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    out.values.push_back(values(i));
    out.vectors.emplace_back(vectors.col(i));
  }
}

ComplexPairs from_dense(const Eigen::EigenSolver<Dense>& es, const std::vector<int>& keep) {
  ComplexPairs out;
  for (const int i : keep) {
    out.values.push_back(es.eigenvalues()(i));
    out.vectors.emplace_back(es.eigenvectors().col(i));
  }
  return out;
}

/// Indices of the `count` values of least |v - shift| (ties by index).
std::vector<int> nearest(const Eigen::VectorXcd& v, int count, double shift) {
  std::vector<int> order(v.size());
  for (int i = 0; i < static_cast<int>(v.size()); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(v(a) - shift) < std::abs(v(b) - shift); });
  order.resize(std::min<std::size_t>(order.size(), count));
  return order;
}

}  // namespace

SymmetricPairs symmetric_lowest(const SparseMatrix& a, int count, double shift) {
  SymmetricPairs out;
  const int n = static_cast<int>(a.rows());
  count = std::min(count, n);
  if (n <= kDenseLimit || count >= n - 1) {
    const Dense d(a);
    const Eigen::SelfAdjointEigenSolver<Dense> es(0.5 * (d + d.transpose()));
    if (es.info() != Eigen::Success) {
      out.ok = false;
      out.message = "the dense symmetric eigensolver failed";
      return out;
    }
    for (int i = 0; i < count; ++i) {
      out.values.push_back(es.eigenvalues()(i));
      out.vectors.emplace_back(es.eigenvectors().col(i));
    }
    return out;
  }
  SymmetricShiftSolve op(a);
  Spectra::SymEigsShiftSolver<SymmetricShiftSolve> eigs(op, count, subspace_size(count, n), shift);
  if (!op.ok()) {
    out.ok = false;
    out.message = "the shifted stiffness matrix could not be factored";
    return out;
  }
  run_krylov(eigs, Spectra::SortRule::SmallestAlge, "Lanczos", out);
  return out;
}

ComplexPairs first_order_nearest(const SparseMatrix& a, const SparseMatrix& g, int count,
                                 double shift) {
  const int n = static_cast<int>(a.rows());
  const int size = 2 * n;
  count = std::min(count, size);
  if (size <= kDenseLimit || count >= size - 2) {
    Dense b = Dense::Zero(size, size);
    b.topRightCorner(n, n).setIdentity();
    b.bottomLeftCorner(n, n) = -Dense(a);
    b.bottomRightCorner(n, n) = -Dense(g);
    const Eigen::EigenSolver<Dense> es(b);
    if (es.info() != Eigen::Success) {
      ComplexPairs out;
      out.ok = false;
      out.message = "the dense eigensolver failed";
      return out;
    }
    return from_dense(es, nearest(es.eigenvalues(), count, shift));
  }
  ComplexPairs out;
  FirstOrderShiftSolve op(a, g);
  Spectra::GenEigsRealShiftSolver<FirstOrderShiftSolve> eigs(op, count, subspace_size(count, size),
                                                             shift);
  if (!op.ok()) {
    out.ok = false;
    out.message = "the shifted first-order matrix could not be factored";
    return out;
  }
  run_krylov(eigs, Spectra::SortRule::SmallestMagn, "Arnoldi", out);
  return out;
}

ComplexPairs largest_of_inverse_product(const SparseMatrix& k0, const SparseMatrix& k1, int count) {
  const int n = static_cast<int>(k0.rows());
  count = std::min(count, n);
  ComplexPairs out;
  if (n <= kDenseLimit || count >= n - 2) {
    Eigen::FullPivLU<Dense> lu{Dense(k0)};
    if (!lu.isInvertible()) {
      out.ok = false;
      out.message = "the tangent of the unloaded structure is singular";
      return out;
    }
    const Eigen::EigenSolver<Dense> es(lu.solve(Dense(k1)));
    if (es.info() != Eigen::Success) {
      out.ok = false;
      out.message = "the dense eigensolver failed";
      return out;
    }
    const Eigen::VectorXcd v = es.eigenvalues();
    std::vector<int> order(v.size());
    for (int i = 0; i < static_cast<int>(v.size()); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return std::abs(v(a)) > std::abs(v(b)); });
    order.resize(count);
    return from_dense(es, order);
  }
  InverseProduct op(k0, k1);
  if (!op.ok()) {
    out.ok = false;
    out.message = "the tangent of the unloaded structure could not be factored";
    return out;
  }
  Spectra::GenEigsSolver<InverseProduct> eigs(op, count, subspace_size(count, n));
  run_krylov(eigs, Spectra::SortRule::LargestMagn, "Arnoldi", out);
  return out;
}

}  // namespace flexdyn::solvers::eigen
