#pragma once
// Linearized analyses (docs/modal.md): natural frequencies and modes about the reference, a
// static equilibrium or the steady state of the model spinning about a fixed axis, and linearized
// buckling. The equations on the free dofs, in the update x <- x + u, R <- R exp([theta x]) of the
// static tangent (translations global, rotations in the node axes b):
//   M q'' + G q' + K q = 0,  q = (u, theta),
// K the exact tangent of the static residual (elastic, geometric and load stiffness; with spin
// the centrifugal and gyroscopic stiffness), M the lumped inertia of the dynamic analysis, G the
// Coriolis and gyroscopic terms of the spinning state (zero without spin).

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "flexdyn/solvers/static_solver.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"

namespace flexdyn::solvers {

/// M q'' + G q' + K q = 0 on the free dofs (Structure::dof numbering).
struct LinearizedSystem {
  system::SparseMatrix k, m, g;
  system::SparseMatrix w;       // L^-1 of M = L L^T (block diagonal): the problem is solved in W q
  bool has_gyroscopic = false;  // g is not zero
  std::vector<char> translation;  // per free dof: 1 for ux uy uz (the shapes' scaling)
};

/// An eigenvalue below this fraction of the largest diagonal ratio K_ii / M_ii (an estimate of
/// the highest omega^2) is a rigid-body (zero-frequency) mode: omega below 1e-6 of the highest
/// frequency, where round-off of the stiffness puts the computed zero eigenvalues
/// (docs/modal.md).
inline constexpr double kRigidModeFraction = 1.0e-12;

struct LinearMode {
  std::complex<double> eigenvalue;  // s of q ~ exp(s t)
  double omega = 0.0;               // |Im s|, rad per time unit; 0 for a rigid-body mode
  double frequency = 0.0;           // omega / (2 pi)
  double damping_ratio = 0.0;       // -Re s / |s|; 0 for a rigid-body mode
  bool rigid = false;
  system::Vector shape;  // free dofs: real part, largest translation 1 (or rotation if none)
};

struct EigenReport {
  bool ok = true;
  std::string message;
  std::vector<LinearMode> modes;  // lowest |s| first
  bool symmetric = true;          // solved as a symmetric problem (K symmetric, G zero)
  int iterations = 0;             // restarts of the Krylov solver (0: dense solver)
};

/// The `count` modes of least |s| of M q'' + G q' + K q = 0.
EigenReport lowest_modes(const LinearizedSystem& sys, int count);

/// M (node masses and rotational inertia in node axes) on the free dofs.
system::SparseMatrix lumped_mass_matrix(const system::Structure& s,
                                        const system::DynamicSystem& inertia);

/// A steady spin: angular velocity `rate * axis` (global) about the line through `center`.
struct SpinState {
  system::Vec3 axis = system::Vec3::UnitZ();
  system::Vec3 center = system::Vec3::Zero();
  double rate = 0.0;
};

/// Residual of the steady spinning state in the turning frame: the static residual at load
/// `factor` plus the centrifugal forces m w x (w x (x - c)) and gyroscopic moments w0 x J w0,
/// w0 = R^T w, of the lumped inertia; and its tangent (the static one plus the centrifugal and
/// gyroscopic stiffness). r_full receives the full residual (reactions) when given.
void spin_residual_and_tangent(const system::Structure& s, const system::DynamicSystem& inertia,
                               const system::Poses& poses, double factor, const SpinState& spin,
                               system::Vector& r_free, system::SparseMatrix& k, double& force_scale,
                               system::Vector* r_full = nullptr);

/// The linearized equations about `poses` (an equilibrium at `factor`, spinning at `spin`).
LinearizedSystem linearize(const system::Structure& s, const system::DynamicSystem& inertia,
                           const system::Poses& poses, double factor, const SpinState& spin);

/// Newton's method for the steady spinning state at `spin` from `poses` (a converged state at a
/// lower rate), the rate raised in steps of omega^2 that are halved when Newton fails.
IncrementReport solve_steady_spin(const system::Structure& s, const system::DynamicSystem& inertia,
                                  double factor, const SpinState& from, const SpinState& to,
                                  const StaticSettings& settings, system::Poses& poses);

struct BucklingMode {
  double load_factor = 0.0;
  system::Vector shape;  // free dofs, largest translation 1 (or rotation if none)
};

struct BucklingReport {
  bool ok = true;
  std::string message;
  std::vector<BucklingMode> modes;  // least |load_factor| first
  int static_iterations = 0;        // Newton iterations of the nonlinear path (method nonlinear)
  int tangent_evaluations = 0;
};

/// Classical linearized buckling: (K0 + lambda K1) phi = 0 with K0 the tangent of the unloaded
/// reference and K1 = dK/dlambda along the linear solution of the loads (the geometric and load
/// stiffness per unit load factor, with the initial-displacement terms of that first order).
BucklingReport linear_buckling(const system::Structure& s, int count);

/// The load factor at which the tangent along the nonlinear static path turns singular: the path
/// is followed by Newton's method in steps of the linear estimate / max(steps, 10) while the
/// lowest eigenvalue mu of K(lambda) phi = mu K0 phi stays positive; the crossing mu = 0 is then
/// found by the secant method between converged states (bisection where Newton fails beyond a
/// limit point). Reports the first critical factor and its mode; `observer` sees every converged
/// state of the path (docs/modal.md).
BucklingReport nonlinear_buckling(const system::Structure& s, const StaticSettings& settings,
                                  const StepObserver& observer);

/// mu nearest zero of K(lambda) phi = mu K0 phi with K at (poses, factor), and phi.
struct TangentEigen {
  bool ok = false;
  double mu = 0.0;
  system::Vector phi;
};
TangentEigen lowest_tangent_ratio(const system::Structure& s, const system::Poses& poses,
                                  double factor, const system::SparseMatrix& k0);

}  // namespace flexdyn::solvers
