#pragma once
// The implicit integrator of a dynamic analysis: Kennedy & Carpenter's ESDIRK4(3)6L[2]SA
// (ARKODE_ESDIRK436L2SA_6_3_4; Appl. Numer. Math. 146, 2019) stepped by flexdyn itself, with
// ARKODE's Butcher table and SUNDIALS' matrices and linear solvers (KLU, band, dense) for
// Newton's systems (I - h gamma J) dz = -g. Own stepping instead of ARKStep for three things
// ARKStep does not offer (docs/dynamics.md, "The implicit integrator"):
//  - the error estimate filtered by (I - h gamma J)^-1 before its norm is taken, so that the
//    modes the L-stable method damps (h omega >> 1) do not drive the step size, and measured
//    on the entries the caller chooses (EsdirkSettings::error_scale: the configuration);
//  - Newton's first guess from this step's stage derivatives, its convergence judged by its
//    contraction rate, with a floor at the forces' round-off;
//  - the stage derivatives deduced from the stage equations, and a cubic Hermite dense output
//    from the step's end values: no right-hand side beyond Newton's.
// Internal to the solvers library: SUNDIALS types appear here.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace flexdyn::solvers::detail {

/// A fixed step that Newton cannot do whole is done in halves, quarters, ... down to substeps of
/// this fraction of `step` before the run fails.
inline constexpr double kSmallestSubstep = 1.0 / 16.0;

/// A grid step of a fixed-step run done in substeps where Newton cannot do it whole: where it
/// ends, its substep, and how many grid steps were split (EsdirkIntegrator::fixed_step).
class SubstepGrid {
 public:
  /// Whether t lies before the end of the last grid step begun.
  bool inside(double t) const { return t < end_; }
  /// The grid step from t: to t + step, or to t_stop when that is not beyond it, whole.
  void begin(double t, double step, double t_stop) {
    end_ = t_stop - t <= step ? t_stop : t + step;
    substep_ = end_ - t;
    split_ = false;
  }
  /// Halves the substep after a Newton failure; false when it is the smallest already,
  /// kSmallestSubstep of `step` less round-off (the test lies between that level and the one
  /// above, so round-off in the grid step's length never decides it).
  bool halve(double step) {
    if (substep_ < 1.5 * kSmallestSubstep * step) return false;
    if (!split_) ++splits_;
    split_ = true;
    substep_ *= 0.5;
    return true;
  }
  double end() const { return end_; }
  double substep() const { return substep_; }
  long splits() const { return splits_; }

 private:
  double end_ = -std::numeric_limits<double>::infinity();
  double substep_ = 0.0;
  bool split_ = false;  // the present grid step has been halved
  long splits_ = 0;
};

/// f(t, y): 0 when it is finite, nonzero (recoverable) otherwise; ARKODE's ARKRhsFn.
using EsdirkRhs = int (*)(double t, N_Vector y, N_Vector f, void* user_data);
/// df/dy at (t, y) with f = f(t, y) into `jacobian`; ARKODE's ARKLsJacFn.
using EsdirkJacobian = int (*)(double t, N_Vector y, N_Vector f, SUNMatrix jacobian,
                               void* user_data, N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);

struct EsdirkSettings {
  double rtol = 1e-6;
  double atol = 1e-9;
  std::optional<double> fixed_step;  // no error control
  std::optional<double> max_step;
  int max_newton_iterations = 10;
  /// Newton's stage iterations stop when the remaining error, estimated from the contraction
  /// rate theta as theta / (1 - theta) times the last correction, is below this fraction of the
  /// error tolerance (the weighted norm's 1; ARKODE's nlscoef) ...
  double newton_tolerance = 0.1;
  /// ... or when the last correction itself is below this fraction: corrections this small are
  /// the forces' round-off at tight tolerances (docs/dynamics.md), which no iteration removes.
  double newton_floor = 0.01;
  /// A contraction rate above this in a stage asks for a new Jacobian at the next step.
  double slow_rate = 0.3;
  std::vector<double> error_scale;  // per entry, multiplies the error test's weights (empty: 1)
  /// Runs of entries that are one vector's components (first entry, count): their relative
  /// tolerance is of the vector's length, the same for each component, rather than of each
  /// component, so that the weights do not depend on the axes the vector is written in.
  std::vector<std::pair<int, int>> vectors;
};

/// Error weights w_i = 1 / (rtol m_i + atol) of the entries 0 .. n-1, m_i the larger of |a_i|
/// and |b_i| (b may be a), or for the components of one of `vectors` (first entry, count) the
/// larger of the vector's lengths in a and in b (EsdirkSettings::vectors). Shared with the
/// explicit integrator's weights (src/solvers/dynamic_solver.cpp).
void vector_error_weights(const double* a, const double* b, std::size_t n,
                          const std::vector<std::pair<int, int>>& vectors, double rtol, double atol,
                          double* w);

enum class EsdirkStatus {
  kOk,
  kNewtonFailure,    // Newton did not converge (fixed step, or at the smallest step)
  kStepUnderflow,    // the error test failed down to the smallest step
  kSingular,         // I - h gamma J could not be factored
  kRhsFailure,       // the right-hand side stayed non-finite down to the smallest step
  kJacobianFailure,  // the Jacobian function failed
};

struct EsdirkStats {
  long steps = 0;
  long rejected_steps = 0;  // error-test failures
  long split_steps = 0;     // fixed steps whose Newton iteration failed, done in substeps
  long newton_iterations = 0;
  long jacobians = 0;
  long rhs_evaluations = 0;  // by the integrator (the Jacobian function counts its own)
};

class EsdirkIntegrator {
 public:
  /// y: the state (the caller's vector, advanced in place). jacobian: a matrix of the kind
  /// `linear_solver` was made for, owned by the caller; the integrator clones it for
  /// I - h gamma J and solves with linear_solver (also the caller's).
  EsdirkIntegrator(N_Vector y, SUNMatrix jacobian, SUNLinearSolver linear_solver, EsdirkRhs rhs,
                   EsdirkJacobian jac, void* user_data, const EsdirkSettings& settings);
  ~EsdirkIntegrator();
  EsdirkIntegrator(const EsdirkIntegrator&) = delete;
  EsdirkIntegrator& operator=(const EsdirkIntegrator&) = delete;

  /// Starts (or starts again after the caller changed y) at (t, y): f(t, y) anew, no step to
  /// interpolate in, the Jacobian computed again.
  EsdirkStatus reset(double t);
  /// Goes on at (t, y) after the caller moved y by a small amount (the joints' projection, of
  /// the order of the tolerances): f(t, y) anew, the last step (for Newton's first guess and
  /// the dense output) and the Jacobian kept.
  EsdirkStatus resume(double t);
  /// One step towards t_stop (never beyond it; the step that reaches it ends exactly there).
  /// Fixed steps lie on the grid t_0 + k step; one whose Newton iteration fails even with a
  /// Jacobian of the failing stage is done in halves, quarters, ... (at least 1/16 of it), each
  /// substep returned as a step, and the next fixed step is whole again.
  EsdirkStatus step(double t_stop);
  /// The state at t within the last step, by the cubic Hermite interpolant of the step's ends.
  void interpolate(double t, double* out) const;

  double t() const { return t_; }
  const EsdirkStats& stats() const { return stats_; }

 private:
  enum class Attempt { kAccepted, kRejected, kNewtonFailed, kFatal };
  Attempt attempt(double h);
  /// Newton on stage `stage` from z; `f_at_z`: f_z_ holds f(t_stage, z) already.
  bool solve_stage(int stage, double h, const double* r, double* z, bool& slow,
                   bool f_at_z = false);
  double weighted_norm(const double* v) const;
  bool update_matrix(double h);
  EsdirkStatus adaptive_step(double t_stop);
  EsdirkStatus fixed_step(double t_stop);
  /// J at (t, y) with f = f(t, y), to be factored anew.
  bool evaluate_jacobian(double t, N_Vector y, N_Vector f);
  /// J at the present step's start.
  bool refresh_jacobian() { return evaluate_jacobian(t_, y_, f_n_); }
  /// J at (t, z), f(t, z) computed for it into f_z_ (solve_stage's first f): a stage's Jacobian.
  bool refresh_jacobian_at(double t, N_Vector z);
  /// The error weights 1 / (rtol m + atol), m the larger of the magnitudes of a and b (b may
  /// be a): |a_i|, or a vector's length for its components (EsdirkSettings::vectors).
  void set_weights(const double* a, const double* b);
  void set_weights(const double* y) { set_weights(y, y); }
  double initial_step(double t_stop);
  void predict(int stage, double h, const double* r, double* z) const;

  static constexpr int kStages = 6;
  std::array<std::array<double, kStages>, kStages> a_{};
  std::array<double, kStages> b_{}, d_{}, c_{};
  double gamma_ = 0.0;

  N_Vector y_;
  SUNMatrix jacobian_, matrix_;
  SUNLinearSolver solver_;
  EsdirkRhs rhs_;
  EsdirkJacobian jac_;
  void* user_data_;
  EsdirkSettings settings_;
  sunindextype n_;

  // vectors of the state's length (N_Vectors where SUNDIALS needs them)
  N_Vector z_, g_, delta_, f_z_, tmp1_, tmp2_, tmp3_, f_n_;
  std::array<N_Vector, kStages> stage_f_{};
  std::vector<double> y_n_, weights_, r_, y_prev_, f_prev_;

  double t_ = 0.0;
  double t_prev_ = 0.0;
  double h_ = 0.0;                 // the next step to try
  double h_factored_ = 0.0;        // h of the factored I - h gamma J (0: none)
  bool jacobian_current_ = false;  // J at the present step's start
  bool jacobian_valid_ = false;    // J exists (perhaps from an earlier step)
  bool history_ = false;           // y_prev_, f_prev_, t_prev_ hold the last step's start
  SubstepGrid grid_;               // the fixed step's grid point and substep
  double error_prev_ = 1.0;        // last accepted step's error norm (PI control)
  bool rejected_last_ = false;
  EsdirkStatus fatal_ = EsdirkStatus::kOk;  // what ended an Attempt::kFatal
  EsdirkStats stats_;
};

}  // namespace flexdyn::solvers::detail
