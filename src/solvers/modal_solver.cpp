#include "flexdyn/solvers/modal_solver.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "eigen_problems.hpp"
#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::solvers {

namespace {

using rotations::skew;
using system::Mat3;
using system::Poses;
using system::SparseMatrix;
using system::Vec3;
using system::Vector;
using Triplets = std::vector<Eigen::Triplet<double>>;

/// Adds the 3x3 block b at node n's components (first, first + 3) to the free triplets.
void add_block(const system::Structure& s, int n, int first, const Mat3& b, Triplets& t) {
  for (int i = 0; i < 3; ++i) {
    const int di = s.dof(n, first + i);
    if (di < 0) continue;
    for (int j = 0; j < 3; ++j) {
      const int dj = s.dof(n, first + j);
      if (dj >= 0 && b(i, j) != 0.0) t.emplace_back(di, dj, b(i, j));
    }
  }
}

SparseMatrix from_triplets(int n, const Triplets& t) {
  SparseMatrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

/// max |k_ij - k_ji| / max |k_ij|.
double asymmetry(const SparseMatrix& k) {
  const SparseMatrix d = k - SparseMatrix(k.transpose());
  double dmax = 0.0, kmax = 0.0;
  for (int c = 0; c < d.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(d, c); it; ++it)
      dmax = std::max(dmax, std::abs(it.value()));
  for (int c = 0; c < k.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(k, c); it; ++it)
      kmax = std::max(kmax, std::abs(it.value()));
  return kmax > 0.0 ? dmax / kmax : 0.0;
}

/// |Re s| / |s| below this is round-off in a conservative gyroscopic problem: the Arnoldi's
/// residual 1e-10 and the sqrt(eps) ~ 1e-8 split of defective double eigenvalues.
constexpr double kConservativeRoundOff = 1.0e-7;

/// K is treated as symmetric when its asymmetry is below this: the equilibrium residual at the
/// solver's tolerance leaves ~1e-10, a follower load's stiffness far more.
constexpr double kSymmetryTolerance = 1.0e-9;

/// Per free dof: true for a translation (ux uy uz).
std::vector<char> translation_dofs(const system::Structure& s) {
  std::vector<char> t(s.free_dof_count(), 0);
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 3; ++c)
      if (s.dof(n, c) >= 0) t[s.dof(n, c)] = 1;
  return t;
}

/// The real shape of a (complex) mode: divided by its largest translation (its largest rotation
/// when it has no translation), so that entry is 1, then the real part.
Vector scaled_shape(const Eigen::VectorXcd& phi, const std::vector<char>& translation) {
  int best = -1, best_any = 0;
  for (int i = 0; i < static_cast<int>(phi.size()); ++i) {
    if (std::abs(phi(i)) > std::abs(phi(best_any))) best_any = i;
    if (translation[i] && (best < 0 || std::abs(phi(i)) > std::abs(phi(best)))) best = i;
  }
  if (best < 0 || std::abs(phi(best)) <= 1e-12 * std::abs(phi(best_any))) best = best_any;
  const std::complex<double> c = phi(best);
  if (c == 0.0) return Vector::Zero(phi.size());
  return (phi / c).real();
}

/// W = L^-1 with M = L L^T, node by node (M is block diagonal): 1 / sqrt(m) for the free
/// translations, the inverse Cholesky factor of the free rotations' block of J. Empty when a
/// block is not positive definite.
SparseMatrix inverse_mass_factor(const system::Structure& s, const system::DynamicSystem& inertia) {
  Triplets t;
  for (int n = 0; n < s.node_count(); ++n) {
    for (int c = 0; c < 3; ++c) {
      const int d = s.dof(n, c);
      if (d < 0) continue;
      if (!(inertia.lumped_mass(n) > 0.0)) return SparseMatrix();
      t.emplace_back(d, d, 1.0 / std::sqrt(inertia.lumped_mass(n)));
    }
    int free[3], k = 0;
    for (int c = 0; c < 3; ++c)
      if (s.dof(n, 3 + c) >= 0) free[k++] = c;
    if (k == 0) continue;
    Eigen::MatrixXd j(k, k);
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) j(a, b) = inertia.lumped_inertia(n)(free[a], free[b]);
    const Eigen::LLT<Eigen::MatrixXd> llt(j);
    if (llt.info() != Eigen::Success) return SparseMatrix();
    const Eigen::MatrixXd l_inv = llt.matrixL().solve(Eigen::MatrixXd::Identity(k, k));
    for (int a = 0; a < k; ++a)
      for (int b = 0; b <= a; ++b)
        t.emplace_back(s.dof(n, 3 + free[a]), s.dof(n, 3 + free[b]), l_inv(a, b));
  }
  return from_triplets(s.free_dof_count(), t);
}

/// The centrifugal force m w x (w x (x - c)) per node and the gyroscopic moment w0 x J w0 with
/// w0 = R^T w (node axes): the terms of the steady state in the turning frame.
struct SpinLoads {
  std::vector<Vec3> force, moment;
};

SpinLoads spin_loads(const system::Structure& s, const system::DynamicSystem& inertia,
                     const Poses& poses, const SpinState& spin) {
  SpinLoads out;
  const Vec3 w = spin.rate * spin.axis;
  for (int n = 0; n < s.node_count(); ++n) {
    const Vec3 x = poses.x[n] - spin.center;
    out.force.push_back(inertia.lumped_mass(n) * w.cross(w.cross(x)));
    const Vec3 w0 = poses.r[n].transpose() * w;
    out.moment.push_back(w0.cross(inertia.lumped_inertia(n) * w0));
  }
  return out;
}

/// d(m w x (w x x))/dx = m [w x]^2; d(w0 x J w0)/dtheta = ([w0 x] J - [J w0 x]) [w0 x] with
/// dw0 = w0 x dtheta under R <- R exp([dtheta x]).
void add_spin_stiffness(const system::Structure& s, const system::DynamicSystem& inertia,
                        const Poses& poses, const SpinState& spin, Triplets& t) {
  const Vec3 w = spin.rate * spin.axis;
  const Mat3 ww = skew(w) * skew(w);
  for (int n = 0; n < s.node_count(); ++n) {
    add_block(s, n, 0, inertia.lumped_mass(n) * ww, t);
    const Vec3 w0 = poses.r[n].transpose() * w;
    const Mat3& j = inertia.lumped_inertia(n);
    add_block(s, n, 3, (skew(w0) * j - skew<double>(j * w0)) * skew(w0), t);
  }
}

/// Coriolis 2 m [w x] (global) and the gyroscopic J [w0 x] + [w0 x] J - [J w0 x] (node axes):
/// the linearization of m (x'' + 2 w x x') and J omega' + omega x J omega with
/// omega = w0 + w0 x theta + theta'.
void add_gyroscopic(const system::Structure& s, const system::DynamicSystem& inertia,
                    const Poses& poses, const SpinState& spin, Triplets& t) {
  const Vec3 w = spin.rate * spin.axis;
  for (int n = 0; n < s.node_count(); ++n) {
    add_block(s, n, 0, 2.0 * inertia.lumped_mass(n) * skew(w), t);
    const Vec3 w0 = poses.r[n].transpose() * w;
    const Mat3& j = inertia.lumped_inertia(n);
    add_block(s, n, 3, j * skew(w0) + skew(w0) * j - skew<double>(j * w0), t);
  }
}

/// |phi^T K phi| / (|phi|^T |K| |phi|) (entrywise absolute values): round-off, ~1e-16 to 1e-13,
/// for a motion K does not resist (a rigid-body motion, a mechanism); for an elastic mode the
/// strain energy over the same sum without cancellation, about EI / (GA L^2) for bending and
/// independent of the mesh and of the inertia.
double stiffness_cancellation(const SparseMatrix& k, const Vector& phi) {
  double energy = 0.0, absolute = 0.0;
  for (int c = 0; c < k.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(k, c); it; ++it) {
      const double term = it.value() * phi(it.row()) * phi(c);
      energy += term;
      absolute += std::abs(term);
    }
  return absolute > 0.0 ? std::abs(energy) / absolute : 0.0;
}

/// A rigid-body mode also has no strain energy: its cancellation is below this (a slender beam's
/// bending mode has ~(r / L)^2, 1e-8 for r / L = 1e-4).
constexpr double kRigidCancellation = 1.0e-10;

/// Frequency, damping ratio and rigid flag of an eigenvalue s whose mode has the given
/// stiffness_cancellation: rigid when |s|^2 is below the round-off threshold and K does not
/// resist the mode (light rotary inertia alone can put an elastic mode below the threshold).
LinearMode mode_of(std::complex<double> s, double rigid_omega2, double cancellation) {
  LinearMode m;
  m.eigenvalue = s;
  if (std::norm(s) <= rigid_omega2 && cancellation <= kRigidCancellation) {
    m.rigid = true;
    return m;
  }
  m.omega = std::abs(s.imag());
  m.frequency = m.omega / (2.0 * M_PI);
  m.damping_ratio = s.real() == 0.0 ? 0.0 : -s.real() / std::abs(s);  // no -0
  return m;
}

/// The scaled residual of the steady spinning state: |r| over the largest of the applied loads,
/// the spin loads and the reactions.
double spin_scaled_residual(const system::Structure& s, const system::DynamicSystem& inertia,
                            const Poses& poses, double factor, const SpinState& spin,
                            const Vector& r_free, const Vector& r_full) {
  Vector f;
  s.applied_loads(poses, factor, f);
  double reference = f.norm();
  const SpinLoads loads = spin_loads(s, inertia, poses, spin);
  double spin2 = 0.0, reactions2 = 0.0;
  for (int n = 0; n < s.node_count(); ++n) {
    spin2 += loads.force[n].squaredNorm() + loads.moment[n].squaredNorm();
    for (int c = 0; c < 6; ++c)
      if (s.dof(n, c) < 0) reactions2 += r_full(6 * n + c) * r_full(6 * n + c);
  }
  reference = std::max({reference, std::sqrt(spin2), std::sqrt(reactions2)});
  return reference > 0.0 ? r_free.norm() / reference : r_free.norm();
}

/// Newton's method for the steady state at one rate.
IncrementReport spin_newton(const system::Structure& s, const system::DynamicSystem& inertia,
                            double factor, const SpinState& spin, const StaticSettings& settings,
                            Poses& poses) {
  IncrementReport report;
  report.factor = factor;
  Vector r, r_full;
  SparseMatrix k;
  Eigen::SparseLU<SparseMatrix> lu;
  bool analysed = false;
  for (int it = 0;; ++it) {
    double force_scale = 0.0;
    spin_residual_and_tangent(s, inertia, poses, factor, spin, r, k, force_scale, &r_full);
    const double scaled = spin_scaled_residual(s, inertia, poses, factor, spin, r, r_full);
    report.residuals.push_back(scaled);
    if (!std::isfinite(scaled)) {
      report.reason = "non-finite residual";
      return report;
    }
    if (scaled <= settings.tolerance || r.size() == 0) {
      report.converged = true;
      return report;
    }
    if (it >= settings.max_iterations) {
      report.reason = fmt::format("no convergence in {} iterations", settings.max_iterations);
      return report;
    }
    if (!analysed) {
      lu.analyzePattern(k);
      analysed = true;
    }
    lu.factorize(k);
    if (lu.info() != Eigen::Success) {
      report.reason = "singular tangent";
      return report;
    }
    const Vector delta = -lu.solve(r);
    s.apply_increment(poses, delta, 1.0);
    ++report.iterations;
    if (correction_at_roundoff(s, poses, delta)) {
      report.converged = true;
      report.at_roundoff = true;
      return report;
    }
  }
}

SpinState at_rate(const SpinState& spin, double rate) {
  SpinState out = spin;
  out.rate = rate;
  return out;
}

/// The unloaded reference, its tangent K0, the tangent at load factor 1 there (K0 plus the load
/// stiffness of follower loads) and the linear solution u1 = -K0^-1 r(1) of the loads (zero when
/// K0 is singular, which the eigensolver's factorization of K0 then reports).
struct LinearSolution {
  Poses reference;
  SparseMatrix k0, loaded;
  Vector u;
};

LinearSolution linear_solution(const system::Structure& s) {
  LinearSolution lin;
  lin.reference = s.initial_poses();
  Vector r0, r1;
  double scale = 0.0;
  s.residual_and_tangent(lin.reference, 0.0, r0, lin.k0, scale);
  s.residual_and_tangent(lin.reference, 1.0, r1, lin.loaded, scale);
  Eigen::SparseLU<SparseMatrix> lu(lin.k0);
  lin.u = lu.info() == Eigen::Success ? Vector(-lu.solve(r1)) : Vector::Zero(r1.size());
  return lin;
}

/// The paper's kinematics' K1: dK/dlambda along the linear solution by central differences of
/// step h in the load factor (exact for the load stiffness, which is linear in lambda; error
/// ~ (h / lambda_cr)^2 for the geometric terms; it holds the initial-displacement terms too).
SparseMatrix tangent_derivative(const system::Structure& s, const LinearSolution& lin, double h) {
  Vector r;
  double scale = 0.0;
  SparseMatrix kp, km;
  Poses plus = lin.reference, minus = lin.reference;
  s.apply_increment(plus, lin.u, h);
  s.apply_increment(minus, lin.u, -h);
  s.residual_and_tangent(plus, h, r, kp, scale);
  s.residual_and_tangent(minus, -h, r, km, scale);
  return (kp - km) / (2.0 * h);
}

/// Section resultants (N, M) of every element at `poses`.
std::vector<elements::BeamSection> element_resultants(const system::Structure& s,
                                                      const Poses& poses) {
  std::vector<elements::BeamSection> out(s.element_count());
  for (int e = 0; e < s.element_count(); ++e) {
    const model::Element& el = s.model().elements[e];
    out[e] = elements::section_state(s.kinematics(), s.geometry(e), s.stiffness(e),
                                     {poses.x[el.node_i], poses.r[el.node_i]},
                                     {poses.x[el.node_j], poses.r[el.node_j]});
  }
  return out;
}

/// The classical K1 (relative kinematics): the geometric stiffness K_sigma of the element
/// resultants S1 of the linear solution (the resultants' derivative along u1, by central
/// differences of a step that moves the structure by 1e-6 of its size) at the reference, plus the
/// load stiffness per unit factor (follower loads).
SparseMatrix stress_stiffness(const system::Structure& s, const LinearSolution& lin) {
  double size = 0.0, largest = 0.0;
  for (int n = 0; n < s.node_count(); ++n)
    size = std::max(size, (lin.reference.x[n] - lin.reference.x[0]).lpNorm<Eigen::Infinity>());
  size = std::max(size, 1e-300);
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 6; ++c)
      if (s.dof(n, c) >= 0)
        largest = std::max(largest, std::abs(lin.u(s.dof(n, c))) * (c < 3 ? 1.0 : size));
  const double h = largest > 0.0 ? 1e-6 * size / largest : 1.0;
  Poses plus = lin.reference, minus = lin.reference;
  s.apply_increment(plus, lin.u, h);
  s.apply_increment(minus, lin.u, -h);
  const std::vector<elements::BeamSection> sp = element_resultants(s, plus);
  const std::vector<elements::BeamSection> sm = element_resultants(s, minus);
  std::vector<elements::BeamSection> s1(sp.size());
  for (std::size_t e = 0; e < sp.size(); ++e) {
    s1[e].force = (sp[e].force - sm[e].force) / (2.0 * h);
    s1[e].moment = (sp[e].moment - sm[e].moment) / (2.0 * h);
  }
  SparseMatrix k_sigma;
  s.geometric_stiffness(lin.reference, s1, k_sigma);
  return k_sigma + (lin.loaded - lin.k0);
}

/// Real eigenvalues nu of k0^-1 k1 give load factors -1 / nu; complex ones are dropped.
std::vector<BucklingMode> buckling_factors(const SparseMatrix& k0, const SparseMatrix& k1,
                                           int count, const std::vector<char>& translation,
                                           std::string& message) {
  std::vector<BucklingMode> out;
  const eigen::ComplexPairs pairs = eigen::largest_of_inverse_product(k0, k1, count + 4);
  if (!pairs.ok) {
    message = pairs.message;
    return out;
  }
  for (std::size_t i = 0; i < pairs.values.size(); ++i) {
    const std::complex<double> nu = pairs.values[i];
    if (std::abs(nu.imag()) > 1e-8 * std::abs(nu) || nu == 0.0) continue;
    BucklingMode m;
    m.load_factor = -1.0 / nu.real();
    m.shape = scaled_shape(pairs.vectors[i], translation);
    out.push_back(std::move(m));
  }
  std::stable_sort(out.begin(), out.end(), [](const BucklingMode& a, const BucklingMode& b) {
    return std::abs(a.load_factor) < std::abs(b.load_factor);
  });
  if (static_cast<int>(out.size()) > count) out.resize(count);
  return out;
}

}  // namespace

SparseMatrix lumped_mass_matrix(const system::Structure& s, const system::DynamicSystem& inertia) {
  Triplets t;
  for (int n = 0; n < s.node_count(); ++n) {
    add_block(s, n, 0, inertia.lumped_mass(n) * Mat3::Identity(), t);
    add_block(s, n, 3, inertia.lumped_inertia(n), t);
  }
  return from_triplets(s.free_dof_count(), t);
}

void spin_residual_and_tangent(const system::Structure& s, const system::DynamicSystem& inertia,
                               const Poses& poses, double factor, const SpinState& spin,
                               Vector& r_free, SparseMatrix& k, double& force_scale,
                               Vector* r_full) {
  Vector full;
  s.residual_and_tangent(poses, factor, r_free, k, force_scale, &full);
  if (spin.rate != 0.0) {
    const SpinLoads loads = spin_loads(s, inertia, poses, spin);
    for (int n = 0; n < s.node_count(); ++n) {
      full.segment<3>(6 * n) += loads.force[n];
      full.segment<3>(6 * n + 3) += loads.moment[n];
      for (int c = 0; c < 6; ++c) {
        const int d = s.dof(n, c);
        if (d >= 0) r_free(d) = full(6 * n + c);
      }
    }
    Triplets t;
    add_spin_stiffness(s, inertia, poses, spin, t);
    k = k + from_triplets(s.free_dof_count(), t);
  }
  if (r_full) *r_full = std::move(full);
}

LinearizedSystem linearize(const system::Structure& s, const system::DynamicSystem& inertia,
                           const Poses& poses, double factor, const SpinState& spin) {
  LinearizedSystem sys;
  Vector r;
  double scale = 0.0;
  spin_residual_and_tangent(s, inertia, poses, factor, spin, r, sys.k, scale);
  sys.m = lumped_mass_matrix(s, inertia);
  sys.w = inverse_mass_factor(s, inertia);
  Triplets t;
  if (spin.rate != 0.0) add_gyroscopic(s, inertia, poses, spin, t);
  sys.g = from_triplets(s.free_dof_count(), t);
  sys.has_gyroscopic = spin.rate != 0.0;
  sys.translation = translation_dofs(s);
  return sys;
}

EigenReport lowest_modes(const LinearizedSystem& sys, int count) {
  EigenReport report;
  const int n = static_cast<int>(sys.k.rows());
  if (n == 0 || count < 1) return report;
  const SparseMatrix& w = sys.w;
  if (w.rows() != n) {
    report.ok = false;
    report.message = "the mass matrix is not positive definite";
    return report;
  }
  const SparseMatrix wt = w.transpose();
  const SparseMatrix a = w * sys.k * wt;
  double lambda_max = 0.0;
  for (int i = 0; i < n; ++i) lambda_max = std::max(lambda_max, std::abs(a.coeff(i, i)));
  const double rigid = kRigidModeFraction * lambda_max;
  // the rigid-body threshold's tenth: below every flexible eigenvalue, above round-off
  const double shift = -0.1 * rigid;
  const bool symmetric_k = asymmetry(sys.k) <= kSymmetryTolerance;
  report.symmetric = !sys.has_gyroscopic && symmetric_k;
  if (report.symmetric) {
    const eigen::SymmetricPairs pairs = eigen::symmetric_lowest(a, count, shift);
    report.iterations = pairs.iterations;
    if (!pairs.ok) {
      report.ok = false;
      report.message = pairs.message;
      return report;
    }
    for (std::size_t i = 0; i < pairs.values.size(); ++i) {
      const double lambda = pairs.values[i];
      const std::complex<double> s =
          lambda >= 0.0 ? std::complex<double>(0.0, std::sqrt(lambda)) : std::sqrt(-lambda);
      Vector shape = scaled_shape(wt * pairs.vectors[i], sys.translation);
      LinearMode m = mode_of(s, rigid, stiffness_cancellation(sys.k, shape));
      m.shape = std::move(shape);
      report.modes.push_back(std::move(m));
    }
    return report;
  }
  const SparseMatrix g = w * sys.g * wt;
  const eigen::ComplexPairs pairs =
      eigen::first_order_nearest(a, g, std::min(2 * count + 2, 2 * n), -std::sqrt(0.1 * rigid));
  report.iterations = pairs.iterations;
  if (!pairs.ok) {
    report.ok = false;
    report.message = pairs.message;
    return report;
  }
  // one of each conjugate pair (Im s > 0), and of real pairs +-s the positive one
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < pairs.values.size(); ++i) {
    const std::complex<double> s = pairs.values[i];
    const double tiny = 1e-10 * std::max(std::abs(s), std::sqrt(rigid));
    if (s.imag() < -tiny) continue;
    if (std::abs(s.imag()) <= tiny && s.real() < 0.0) {
      bool partner = false;
      for (std::size_t j = 0; j < pairs.values.size(); ++j)
        partner = partner || (j != i && std::abs(pairs.values[j] + s) <= 1e-6 * std::abs(s) + tiny);
      if (partner) continue;
    }
    keep.push_back(i);
  }
  std::stable_sort(keep.begin(), keep.end(), [&](std::size_t x, std::size_t y) {
    return std::abs(pairs.values[x]) < std::abs(pairs.values[y]);
  });
  // A rigid-body motion q = a + b t puts a double eigenvalue s = 0 in the first-order form: one
  // mode per two zero eigenvalues.
  const auto is_rigid = [&](std::size_t i) { return std::norm(pairs.values[i]) <= rigid; };
  const long zeros = std::count_if(keep.begin(), keep.end(), is_rigid);
  long dropped = 0;
  std::erase_if(keep, [&](std::size_t i) { return is_rigid(i) && dropped++ < zeros / 2; });
  if (static_cast<int>(keep.size()) > count) keep.resize(count);
  for (const std::size_t i : keep) {
    const Eigen::VectorXcd y = pairs.vectors[i].head(n);
    Vector shape = scaled_shape(wt.cast<std::complex<double>>() * y, sys.translation);
    std::complex<double> s = pairs.values[i];
    // K symmetric and G skew (no damping, conservative loads): the stable eigenvalues lie on the
    // imaginary axis; a real part below the Arnoldi's round-off (defective double eigenvalues
    // split by ~sqrt(eps)) is dropped, so such a model reports damping_ratio 0 as it should
    if (symmetric_k && std::abs(s.real()) <= kConservativeRoundOff * std::abs(s))
      s = std::complex<double>(0.0, s.imag());
    LinearMode m = mode_of(s, rigid, stiffness_cancellation(sys.k, shape));
    m.shape = std::move(shape);
    report.modes.push_back(std::move(m));
  }
  return report;
}

IncrementReport solve_steady_spin(const system::Structure& s, const system::DynamicSystem& inertia,
                                  double factor, const SpinState& from, const SpinState& to,
                                  const StaticSettings& settings, Poses& poses) {
  const double a2 = from.rate * from.rate, b2 = to.rate * to.rate;
  double done = 0.0, step = 1.0;
  int cuts = 0;
  IncrementReport last;
  while (done < 1.0) {
    const double next = std::min(1.0, done + step);
    Poses trial = poses;
    last = spin_newton(s, inertia, factor, at_rate(to, std::sqrt(a2 + next * (b2 - a2))), settings,
                       trial);
    if (last.converged) {
      poses = std::move(trial);
      done = next;
      continue;
    }
    if (++cuts > settings.max_cuts) {
      last.reason = fmt::format("steady state at spin rate {}: {} (after {} step cuts)", to.rate,
                                last.reason, settings.max_cuts);
      return last;
    }
    step *= 0.5;
  }
  return last;
}

BucklingReport linear_buckling(const system::Structure& s, int count) {
  BucklingReport report;
  const std::vector<char> translation = translation_dofs(s);
  const LinearSolution lin = linear_solution(s);
  report.tangent_evaluations = 2;
  const auto solve = [&](const SparseMatrix& k1) {
    report.modes = buckling_factors(lin.k0, k1, count, translation, report.message);
    report.ok = !report.modes.empty();
    if (!report.ok && report.message.empty())
      report.message = "no buckling load factor: the loads do not reduce the stiffness";
  };
  if (s.kinematics() == elements::Kinematics::kRelative) {
    solve(stress_stiffness(s, lin));
    return report;
  }
  // The paper's kinematics has no geometric stiffness of given resultants: K1 = dK/dlambda with
  // the step 1e-5 first, then 1e-5 of the estimate, where truncation (h / lambda)^2 and
  // round-off eps lambda / h are both ~1e-10.
  constexpr double kRelativeStep = 1.0e-5;
  solve(tangent_derivative(s, lin, kRelativeStep));
  report.tangent_evaluations += 2;
  if (!report.ok) return report;
  const double estimate = std::abs(report.modes.front().load_factor);
  if (estimate > 10.0 || estimate < 0.1) {
    solve(tangent_derivative(s, lin, kRelativeStep * estimate));
    report.tangent_evaluations += 2;
  }
  return report;
}

TangentEigen lowest_tangent_ratio(const system::Structure& s, const Poses& poses, double factor,
                                  const SparseMatrix& k0) {
  TangentEigen out;
  Vector r;
  SparseMatrix k;
  double scale = 0.0;
  s.residual_and_tangent(poses, factor, r, k, scale);
  // the eigenvalues nu = 1 / mu of K^-1 K0 of largest magnitude: mu nearest zero
  const eigen::ComplexPairs pairs = eigen::largest_of_inverse_product(k, k0, 4);
  if (!pairs.ok) {
    out.ok = true;  // K singular: mu = 0 to round-off
    out.mu = 0.0;
    return out;
  }
  double best = 0.0;
  for (std::size_t i = 0; i < pairs.values.size(); ++i) {
    const std::complex<double> nu = pairs.values[i];
    if (std::abs(nu.imag()) > 1e-8 * std::abs(nu)) continue;
    if (std::abs(nu.real()) > std::abs(best)) {
      best = nu.real();
      out.phi = pairs.vectors[i].real();
    }
  }
  out.ok = best != 0.0;
  out.mu = out.ok ? 1.0 / best : 0.0;
  return out;
}

namespace {

/// A converged state of the nonlinear path.
struct PathPoint {
  double factor = 0.0;
  double mu = 1.0;
  Poses poses;
  Vector phi;
};

/// The next trial factor in [lo, hi]: the secant root of mu when both ends are converged states,
/// kept 1 % inside the bracket; the midpoint when Newton failed at hi.
double next_trial(const PathPoint& lo, double hi, double mu_hi, bool hi_converged) {
  if (!hi_converged) return 0.5 * (lo.factor + hi);
  const double root = lo.factor - lo.mu * (hi - lo.factor) / (mu_hi - lo.mu);
  const double margin = 0.01 * (hi - lo.factor);
  return std::clamp(root, lo.factor + margin, hi - margin);
}

}  // namespace

BucklingReport nonlinear_buckling(const system::Structure& s, const StaticSettings& settings,
                                  const StepObserver& observer) {
  BucklingReport report;
  const BucklingReport linear = linear_buckling(s, 4);
  report.tangent_evaluations = linear.tangent_evaluations;
  double estimate = 0.0;
  for (const auto& m : linear.modes)
    if (m.load_factor > 0.0 && (estimate == 0.0 || m.load_factor < estimate))
      estimate = m.load_factor;
  if (!linear.ok || !(estimate > 0.0)) {
    report.ok = false;
    report.message = linear.ok ? "no positive linear buckling load factor to follow the path to"
                               : linear.message;
    return report;
  }
  Vector r0, r_full;
  SparseMatrix k0;
  double scale = 0.0;
  s.residual_and_tangent(s.initial_poses(), 0.0, r0, k0, scale);
  const auto converged_at = [&](double factor, Poses& poses) {
    const IncrementReport inc = newton_solve(s, factor, settings, poses);
    report.static_iterations += inc.iterations;
    return inc.converged;
  };
  double last_notified = -1.0;
  const auto notify = [&](const PathPoint& p) {
    last_notified = p.factor;
    if (!observer) return;
    Vector r;
    s.residual(p.poses, p.factor, r, &r_full);
    observer(p.factor, p.poses, r_full);
  };
  const int steps = std::max(settings.steps, 10);
  const double h = estimate / steps;
  PathPoint lo;
  lo.poses = s.initial_poses();
  notify(lo);
  // The converged state at `factor` from the last one below the crossing, or none where Newton
  // fails.
  const auto state_at = [&](double factor) -> std::optional<PathPoint> {
    PathPoint p{factor, 0.0, lo.poses, {}};
    if (!converged_at(factor, p.poses)) return std::nullopt;
    TangentEigen e = lowest_tangent_ratio(s, p.poses, factor, k0);
    ++report.tangent_evaluations;
    p.mu = e.mu;
    p.phi = std::move(e.phi);
    return p;
  };
  // hi: the least factor known beyond the crossing, a converged state with mu <= 0 or one where
  // Newton failed (a limit point). Returns true when `p` is below the crossing (it becomes lo).
  double hi = 0.0, mu_hi = 0.0;
  bool hi_converged = false;
  Vector hi_phi;
  const auto place = [&](std::optional<PathPoint> p, double factor) {
    if (p && p->mu > 0.0) {
      lo = std::move(*p);
      return true;
    }
    hi = factor;
    hi_converged = p.has_value();
    if (p) {
      mu_hi = p->mu;
      hi_phi = std::move(p->phi);
    }
    return false;
  };
  bool bracketed = false;
  for (int k = 1; k <= 4 * steps && !bracketed; ++k) {
    std::optional<PathPoint> p = state_at(k * h);
    if (p) notify(*p);
    bracketed = !place(std::move(p), k * h);
  }
  if (!bracketed) {
    report.ok = false;
    report.message = fmt::format(
        "no critical point on the static path up to load factor {:.6g} (4 times the linear "
        "estimate {:.6g})",
        4.0 * estimate, estimate);
    return report;
  }
  constexpr int kMaxRefinements = 60;
  constexpr double kFactorTolerance = 1.0e-9;
  for (int it = 0; it < kMaxRefinements && hi - lo.factor > kFactorTolerance * hi; ++it) {
    const double trial = next_trial(lo, hi, mu_hi, hi_converged);
    place(state_at(trial), trial);
  }
  BucklingMode mode;
  mode.load_factor =
      hi_converged ? lo.factor - lo.mu * (hi - lo.factor) / (mu_hi - lo.mu) : lo.factor;
  const Vector& phi = lo.phi.size() > 0 ? lo.phi : hi_phi;
  mode.shape = scaled_shape(phi.cast<std::complex<double>>(), translation_dofs(s));
  if (lo.factor > last_notified) notify(lo);
  report.modes.push_back(std::move(mode));
  return report;
}

}  // namespace flexdyn::solvers
