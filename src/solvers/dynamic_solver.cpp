#include "flexdyn/solvers/dynamic_solver.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_erk.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "dense_lu_solver.hpp"
#include "esdirk.hpp"
#include "parallel_vector.hpp"

namespace flexdyn::solvers {

namespace {

struct RhsData {
  system::DynamicSystem* sys;
  system::DynamicWorkspace* workspace;
  const system::Vector* scale;      // DynamicSystem::state_scales, for the Jacobian
  long jacobian_rhs = 0;            // right-hand sides spent on difference quotients
  system::SparseMatrix jacobian{};  // DynamicSystem::jacobian, copied into SUNDIALS' matrix
  /// the explicit method's error weights (verner_error_weights): tolerances and the state's
  /// vectors (first entry, count)
  double rtol = 0.0, atol = 0.0;
  std::vector<std::pair<int, int>> vectors{};
};

/// ARKODE's right-hand side: returns 1 (recoverable: ARKODE retries a smaller step) when the
/// derivative is not finite.
int rhs_callback(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<RhsData*>(user_data);
  const double* yv = N_VGetArrayPointer(y);
  double* dv = N_VGetArrayPointer(ydot);
  data->sys->rhs(t, yv, dv, *data->workspace);
  const sunindextype n = N_VGetLength(ydot);
  for (sunindextype k = 0; k < n; ++k)
    if (!std::isfinite(dv[k])) return 1;
  return 0;
}

/// Forward-difference increment of state entry j: sqrt(eps) max(|y_j|, scale_j). ARKODE's own
/// difference quotients take increments from the error weights, sqrt(eps) atol for an entry at
/// zero: 1.5e-17 at the default atol, far below the round-off of the forces.
double difference_increment(double y_j, double scale_j) {
  static const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  return root_eps * std::max(std::abs(y_j), scale_j);
}

/// The Jacobian df/dy of the implicit integrator's Newton iteration by forward differences on a
/// dense matrix, one right-hand side per state entry.
int dense_jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                   N_Vector perturbed, N_Vector f_perturbed, N_Vector /*unused*/) {
  auto* data = static_cast<RhsData*>(user_data);
  const sunindextype n = N_VGetLength(y);
  N_VScale(1.0, y, perturbed);
  double* yp = N_VGetArrayPointer(perturbed);
  const double* f0 = N_VGetArrayPointer(fy);
  const double* f1 = N_VGetArrayPointer(f_perturbed);
  for (sunindextype j = 0; j < n; ++j) {
    const double y_j = yp[j];
    yp[j] = y_j + difference_increment(y_j, (*data->scale)(j));
    const double step = yp[j] - y_j;  // the increment as represented
    ++data->jacobian_rhs;
    if (rhs_callback(t, perturbed, f_perturbed, user_data) != 0) return 1;
    double* column = SUNDenseMatrix_Column(jac, j);
    for (sunindextype i = 0; i < n; ++i) column[i] = (f1[i] - f0[i]) / step;
    yp[j] = y_j;
  }
  return 0;
}

/// The same on a band matrix (half-bandwidth DynamicSystem::jacobian_half_bandwidth): columns
/// 2 m + 1 apart change disjoint rows, so they are perturbed together, 2 m + 1 right-hand sides
/// per Jacobian whatever the model size. The work's row (the last, dense) is left out: nothing
/// depends on the work, so Newton still converges, its correction of W following y's.
int band_jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                  N_Vector perturbed, N_Vector f_perturbed, N_Vector /*unused*/) {
  auto* data = static_cast<RhsData*>(user_data);
  const sunindextype n = N_VGetLength(y);
  const sunindextype work = n - 1;
  const sunindextype mu = SUNBandMatrix_UpperBandwidth(jac);
  const sunindextype ml = SUNBandMatrix_LowerBandwidth(jac);
  const sunindextype width = mu + ml + 1;
  const double* y0 = N_VGetArrayPointer(y);
  const double* f0 = N_VGetArrayPointer(fy);
  const double* f1 = N_VGetArrayPointer(f_perturbed);
  double* yp = N_VGetArrayPointer(perturbed);
  SUNMatZero(jac);
  for (sunindextype group = 0; group < std::min(width, n); ++group) {
    N_VScale(1.0, y, perturbed);
    for (sunindextype j = group; j < n; j += width)
      yp[j] = y0[j] + difference_increment(y0[j], (*data->scale)(j));
    ++data->jacobian_rhs;
    if (rhs_callback(t, perturbed, f_perturbed, user_data) != 0) return 1;
    for (sunindextype j = group; j < n; j += width) {
      const double step = yp[j] - y0[j];
      double* column = SUNBandMatrix_Column(jac, j);  // column[i - j] = J(i, j)
      const sunindextype last = std::min(j + ml, work - 1);
      for (sunindextype i = std::max<sunindextype>(0, j - mu); i <= last; ++i)
        column[i - j] = (f1[i] - f0[i]) / step;
    }
  }
  return 0;
}

/// The exact Jacobian (DynamicSystem::jacobian) into SUNDIALS' compressed-column matrix. Its
/// pattern depends on the model only, so KLU's symbolic analysis of the first call serves
/// every later refactorisation.
int sparse_jacobian(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                    N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  auto* data = static_cast<RhsData*>(user_data);
  data->sys->jacobian(t, N_VGetArrayPointer(y), *data->workspace, data->jacobian);
  // with joints the Jacobian evaluates the right-hand side once (the multipliers at y)
  if (data->sys->structure().constraint_count() > 0) ++data->jacobian_rhs;
  const system::SparseMatrix& j = data->jacobian;
  if (j.nonZeros() > SUNSparseMatrix_NNZ(jac)) return -1;
  sunindextype* columns = SUNSparseMatrix_IndexPointers(jac);
  sunindextype* rows = SUNSparseMatrix_IndexValues(jac);
  double* values = SUNSparseMatrix_Data(jac);
  for (int k = 0; k <= j.outerSize(); ++k) columns[k] = j.outerIndexPtr()[k];
  for (int k = 0; k < j.nonZeros(); ++k) {
    rows[k] = j.innerIndexPtr()[k];
    values[k] = j.valuePtr()[k];
  }
  return std::all_of(values, values + j.nonZeros(), [](double v) { return std::isfinite(v); }) ? 0
                                                                                               : 1;
}

/// One integration's stepping, explicit or implicit, as solve_dynamic's loop sees it: the
/// state vector is the caller's, advanced in place.
class Stepper {
 public:
  virtual ~Stepper() = default;
  /// One step towards t_end; t is where it ended. On failure the reason, t the step's start
  /// (or where the integrator stopped).
  virtual std::optional<std::string> step(double t_end, double& t) = 0;
  /// The state at t within the last step.
  virtual void output(double t, double* out) = 0;
  /// The caller changed the state at t (a re-basing): start again from it.
  virtual void restart(double t) = 0;
  /// The caller projected the state at t onto the joints (a change of the order of the
  /// integrator's tolerances): go on from it.
  virtual void resume_projected(double t) = 0;
  virtual long steps() const = 0;
  virtual void add_statistics(DynamicReport& report) const = 0;
};

/// Owns the SUNDIALS context and the state's N_Vector (over the caller's data).
class Sundials {
 public:
  explicit Sundials(system::Vector& y) {
    SUNContext_Create(nullptr, &ctx_);
    y_ = N_VMake_Serial(static_cast<sunindextype>(y.size()), y.data(), ctx_);
  }
  ~Sundials() {
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;
  SUNContext context() const { return ctx_; }
  N_Vector y() const { return y_; }

 private:
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
};

ARKodeButcherTable verner_fsal_table();
std::string failure_reason(int flag, double t);

/// Why a run stopped where Newton failed in the step from t, and what to do: fixed steps are
/// split down to detail::kSmallestSubstep first, adaptive ones reduced.
std::string newton_failure(double t, bool fixed) {
  return fmt::format(
      "the Newton iteration of the implicit integrator did not converge in the step from t = {}{}",
      t,
      fixed ? fmt::format(", even in substeps of 1/{:.0f} of `step`: reduce `step`, or loosen "
                          "rtol/atol (they set the Newton tolerance)",
                          1.0 / detail::kSmallestSubstep)
            : std::string(" after repeated step reductions: loosen rtol/atol"));
}

constexpr int kNewtonIterations = 10;
/// Newton's tolerance and floor (detail::EsdirkSettings) with joints, about 1/30 of the
/// defaults (0.1, 0.01): at
/// the defaults, and at 1/10 of them, the error Newton leaves with a Jacobian kept over the
/// projected steps raised the flexible four-bar's total energy by up to 3e-5 and 4e-5 of the
/// drive's work (an L-stable step only lowers it); at 1/30 and 1/100 not at all.
constexpr double kJointsNewtonTolerance = 0.003;
constexpr double kJointsNewtonFloor = 0.0003;
/// The contraction rate that asks for a new Jacobian with joints and `inertia: paper`, whose
/// difference quotients take one right-hand side per state entry (a dense Jacobian): 0.5
/// instead of 0.3 took 23 % fewer Jacobians and 13 % less time on the flexible four-bar. Not
/// for `inertia: paper` alone, whose band takes 2 m + 1: on the steel cantilever 0.5 took 46 %
/// more Newton iterations and 35 % more time than 0.3; nor for joints with the exact Jacobian,
/// which costs a few right-hand sides: there 0.3 took 16 to 18 % fewer Newton iterations than
/// 0.5 on the four-bar and the robot arm, 8 % on the boom, and less time on all three.
constexpr double kJointsSlowRate = 0.5;

/// Each node's 3-vectors that start at these offsets of its block, for the error tests'
/// weights (EsdirkSettings::vectors): one relative tolerance of a vector's length for its
/// components. Per component, a component near zero had the absolute tolerance alone: a rod
/// spinning about z gets p_x of second order (p_y p_z), held to atol = 1e-9 alone: 39 923
/// implicit steps in 2 s, by length 1 389, 7e-5 from the converged run (docs/dynamics.md, "The
/// implicit integrator", adaptive steps, item 3).
std::vector<std::pair<int, int>> node_vectors(const system::DynamicSystem& sys,
                                              std::span<const int> offsets) {
  std::vector<std::pair<int, int>> vectors;
  for (int n = 0; n < sys.structure().node_count(); ++n)
    for (const int first : offsets) vectors.emplace_back(sys.node_offset(n) + first, 3);
  return vectors;
}
/// The implicit test's vectors: the displacement and the rotation parameters' vector part (the
/// modified Rodrigues vector, or eps1..3 of the Euler parameters), the configuration it weighs.
constexpr std::array<int, 2> kConfigurationVectors = {0, 9};
/// The explicit test's: with the velocity and the angular velocity, which it includes.
constexpr std::array<int, 4> kStateVectors = {0, 3, 6, 9};

/// ARKODE's error weights (ARKStepWFtolerances) 1 / (rtol m + atol): m = |y_i|, or for the
/// components of a vector its length, as the implicit integrator's test takes them
/// (EsdirkIntegrator::set_weights), so that the test does not depend on the model's axes.
int verner_error_weights(N_Vector y, N_Vector ewt, void* user_data) {
  const auto* data = static_cast<const RhsData*>(user_data);
  const double* yv = N_VGetArrayPointer(y);
  detail::vector_error_weights(yv, yv, static_cast<std::size_t>(N_VGetLength(y)), data->vectors,
                               data->rtol, data->atol, N_VGetArrayPointer(ewt));
  return 0;
}

/// ARKStep: the explicit method, Verner's pair extended as verner_fsal_table() says.
class ArkodeStepper final : public Stepper {
 public:
  ArkodeStepper(system::Vector& y, RhsData& data, const DynamicSettings& settings) : sundials_(y) {
    // fused vector operations: the stage combinations of a 9-stage method in one pass each
    // (without them N_VLinearCombination falls back to repeated linear sums)
    N_VEnableFusedOps_Serial(sundials_.y(), SUNTRUE);
    // ... shared out over the threads on large states, with the serial operations' bits, and
    // so are the element-wise operations and the error test's norm (its sums over fixed chunks)
    detail::share_vector_operations(sundials_.y());
    out_ = N_VClone(sundials_.y());  // the dense output's combinations too
    // ARKStep with an explicit table only, not ERKStep: in SUNDIALS 6.4.1 (Debian 12) ERKStep
    // takes a table with c_s = 1 for first-same-as-last (sundials issue #311, fixed upstream by
    // PR #324) and advances ARKODE_VERNER_8_5_6 at order ~3.3 instead of 6 (fixed steps on
    // y' = y cos t: error ratio 10 per halving, 64 through ARKStep or by hand).
    // tests/solvers/dynamic_solver_test.cpp guards the order; verner_fsal_table() below fixes
    // the dense output as well.
    mem_ = ARKStepCreate(rhs_callback, nullptr, 0.0, sundials_.y(), sundials_.context());
    ARKStepSetUserData(mem_, &data);
    ARKodeButcherTable table = verner_fsal_table();
    ARKStepSetTables(mem_, table->q, table->p, nullptr, table);  // ARKODE copies the table
    ARKodeButcherTable_Free(table);
    data.rtol = settings.rtol;
    data.atol = settings.atol;
    data.vectors = node_vectors(*data.sys, kStateVectors);
    ARKStepWFtolerances(mem_, verner_error_weights);
    if (settings.max_step) ARKStepSetMaxStep(mem_, *settings.max_step);
    if (settings.fixed_step) ARKStepSetFixedStep(mem_, *settings.fixed_step);
    ARKStepSetStopTime(mem_, settings.t_end);
    ARKStepSetMaxNumSteps(mem_, 0);    // one step per call (ARK_ONE_STEP): the default is ample
    ARKStepSetErrFile(mem_, nullptr);  // no ARKODE messages: flexdyn reports one line itself
    t_end_ = settings.t_end;
  }
  ~ArkodeStepper() override {
    ARKStepFree(&mem_);
    N_VDestroy(out_);
  }

  std::optional<std::string> step(double t_end, double& t) override {
    const int flag = ARKStepEvolve(mem_, t_end, sundials_.y(), &t, ARK_ONE_STEP);
    if (flag < 0) return failure_reason(flag, t);
    return std::nullopt;
  }
  void output(double t, double* out) override {
    ARKStepGetDky(mem_, t, 0, out_);
    const double* o = N_VGetArrayPointer(out_);
    std::copy(o, o + N_VGetLength(out_), out);
  }
  void restart(double t) override {
    ARKStepReset(mem_, t, sundials_.y());
    ARKStepSetStopTime(mem_, t_end_);  // a reset clears the stop time
  }
  // a step postprocessing function would make ARKODE evaluate f at every step's end, where the
  // stage of the first-same-as-last table serves (10 % more right-hand sides on the deployable
  // boom): a projected step restarts ARKODE
  void resume_projected(double t) override { restart(t); }
  long steps() const override {
    long n = 0;
    ARKStepGetNumSteps(mem_, &n);
    return n;
  }
  void add_statistics(DynamicReport& report) const override {
    long fails = 0, nfe = 0, nfi = 0;
    ARKStepGetNumErrTestFails(mem_, &fails);
    ARKStepGetNumRhsEvals(mem_, &nfe, &nfi);
    report.rejected_steps = fails;
    report.rhs_evaluations = nfe + nfi;
  }

 private:
  Sundials sundials_;
  N_Vector out_ = nullptr;
  void* mem_ = nullptr;
  double t_end_ = 0.0;
};

/// The implicit integrator's error test on the configuration: 1 for the displacements, the
/// rotation parameters and the work, 0 for the velocities and angular velocities. In modal terms
/// a mode's velocity is omega times its displacement, so a velocity norm weighs the error of the
/// fast modes, which an L-stable step damps on purpose, by omega / omega_1 against the slow
/// ones; the displacements weigh every mode by its amplitude, as the local error estimates of
/// structural dynamics do (Zienkiewicz & Xie 1991). The velocities' errors of the resolved
/// modes still show in the displacements of the steps that follow.
std::vector<double> configuration_error_scale(const system::DynamicSystem& sys) {
  std::vector<double> scale(static_cast<std::size_t>(sys.state_size()), 1.0);
  for (int n = 0; n < sys.structure().node_count(); ++n)
    for (int k = 3; k < 9; ++k) scale[static_cast<std::size_t>(sys.node_offset(n) + k)] = 0.0;
  return scale;
}

/// The implicit method stepped by flexdyn (src/solvers/esdirk.hpp), with fixed or adaptive steps.
/// Newton's matrix: with the exact Jacobian (DynamicSystem::has_analytic_jacobian) sparse, KLU;
/// with difference quotients (`inertia: paper`) in a band, or dense when the band is wide
/// (`inertia: paper` with joints, which couple every node of a mechanism through the
/// multipliers).
class EsdirkStepper final : public Stepper {
 public:
  EsdirkStepper(system::Vector& y, RhsData& data, const DynamicSettings& settings)
      : sundials_(y), data_(data), fixed_(settings.fixed_step.has_value()) {
    const auto n = static_cast<sunindextype>(y.size());
    SUNContext ctx = sundials_.context();
    detail::EsdirkJacobian jacobian = nullptr;
    const sunindextype m = data.sys->jacobian_half_bandwidth();
    if (data.sys->has_analytic_jacobian()) {
      // the exact Jacobian on a sparse matrix, KLU (its pattern sets the capacity)
      data.sys->jacobian(0.0, y.data(), *data.workspace, data.jacobian);
      matrix_ = SUNSparseMatrix(n, n, data.jacobian.nonZeros(), CSC_MAT, ctx);
      linear_solver_ = SUNLinSol_KLU(sundials_.y(), matrix_, ctx);
      jacobian = sparse_jacobian;
    } else if (2 * m + 1 < n / 2) {
      matrix_ = SUNBandMatrix(n, m, m, ctx);
      linear_solver_ = SUNLinSol_Band(sundials_.y(), matrix_, ctx);
      jacobian = band_jacobian;
    } else {
      matrix_ = SUNDenseMatrix(n, n, ctx);
      linear_solver_ = detail::make_dense_lu_solver(ctx, n);
      jacobian = dense_jacobian;
    }
    detail::EsdirkSettings es;
    es.rtol = settings.rtol;
    es.atol = settings.atol;
    es.fixed_step = settings.fixed_step;
    es.max_step = settings.max_step;
    es.max_newton_iterations = kNewtonIterations;
    es.error_scale = configuration_error_scale(*data.sys);
    es.vectors = node_vectors(*data.sys, kConfigurationVectors);
    if (data.sys->structure().constraint_count() > 0) {
      if (!data.sys->has_analytic_jacobian()) es.slow_rate = kJointsSlowRate;
      es.newton_tolerance = kJointsNewtonTolerance;
      es.newton_floor = kJointsNewtonFloor;
    }
    integrator_ = std::make_unique<detail::EsdirkIntegrator>(sundials_.y(), matrix_, linear_solver_,
                                                             rhs_callback, jacobian, &data, es);
    start_ = integrator_->reset(0.0);
  }
  ~EsdirkStepper() override {
    integrator_.reset();
    SUNLinSolFree(linear_solver_);
    SUNMatDestroy(matrix_);
  }

  std::optional<std::string> step(double t_end, double& t) override {
    using detail::EsdirkStatus;
    EsdirkStatus status = start_;
    start_ = EsdirkStatus::kOk;
    if (status == EsdirkStatus::kOk) status = integrator_->step(t_end);
    t = integrator_->t();
    switch (status) {
      case EsdirkStatus::kOk:
        return std::nullopt;
      case EsdirkStatus::kNewtonFailure:
        return newton_failure(t, fixed_);
      case EsdirkStatus::kStepUnderflow:
        return fmt::format("step size underflow at t = {}: the error test failed repeatedly", t);
      case EsdirkStatus::kSingular:
        return fmt::format("the Newton matrix I - gamma J is singular at t = {}", t);
      case EsdirkStatus::kRhsFailure:
      case EsdirkStatus::kJacobianFailure:
        return fmt::format("the state became non-finite at t = {}", t);
    }
    return fmt::format("the implicit integrator failed at t = {}", t);
  }
  void output(double t, double* out) override { integrator_->interpolate(t, out); }
  void restart(double t) override { start_ = integrator_->reset(t); }
  void resume_projected(double t) override { start_ = integrator_->resume(t); }
  long steps() const override { return integrator_->stats().steps; }
  void add_statistics(DynamicReport& report) const override {
    const detail::EsdirkStats& s = integrator_->stats();
    report.rejected_steps = s.rejected_steps;
    report.rhs_evaluations = s.rhs_evaluations + data_.jacobian_rhs;
    report.newton_iterations = s.newton_iterations;
    report.jacobian_evaluations = s.jacobians;
    report.split_steps = s.split_steps;
  }

 private:
  Sundials sundials_;
  RhsData& data_;
  bool fixed_;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  std::unique_ptr<detail::EsdirkIntegrator> integrator_;
  detail::EsdirkStatus start_ = detail::EsdirkStatus::kOk;  // of the last reset
};

std::string failure_reason(int flag, double t) {
  switch (flag) {
    case ARK_ERR_FAILURE:
      return fmt::format("step size underflow at t = {}: the error test failed repeatedly", t);
    case ARK_TOO_CLOSE:
      return "t_end is too close to the start";
    case ARK_RHSFUNC_FAIL:
    case ARK_REPTD_RHSFUNC_ERR:
    case ARK_UNREC_RHSFUNC_ERR:
      return fmt::format("the state became non-finite at t = {}", t);
    default:
      return fmt::format("ARKODE failed at t = {}: {}", t, ARKStepGetReturnFlagName(flag));
  }
}

/// Verner's 6(5) pair (ARKODE_VERNER_8_5_6) extended by a ninth stage that repeats the solution
/// stage: A[8] = b, c[8] = 1, b[8] = d[8] = 0. The method and its error estimate are unchanged,
/// and the ninth stage's derivative is exactly f(t_n+1, y_n+1). Why: SUNDIALS 6.4.1 takes any
/// table whose last node is c = 1 for first-same-as-last (sundials issue #311, fixed upstream
/// by PR #324) and uses the last stage's derivative as f(t_n+1, y_n+1): ERKStep started each step
/// from it (order 3), ARKStep still builds its dense output from it (outputs between steps 30
/// to 1000 times less accurate than the steps). With this table that derivative is right.
ARKodeButcherTable verner_fsal_table() {
  ARKodeButcherTable v = ARKodeButcherTable_LoadERK(ARKODE_VERNER_8_5_6);
  const int s = v->stages;
  ARKodeButcherTable t = ARKodeButcherTable_Alloc(s + 1, SUNTRUE);
  for (int i = 0; i < s; ++i) {
    t->c[i] = v->c[i];
    t->b[i] = v->b[i];
    t->d[i] = v->d[i];
    for (int j = 0; j < s; ++j) t->A[i][j] = v->A[i][j];
  }
  for (int j = 0; j < s; ++j) t->A[s][j] = v->b[j];
  t->c[s] = 1.0;
  t->b[s] = t->d[s] = 0.0;
  t->q = v->q;
  t->p = v->p;
  ARKodeButcherTable_Free(v);
  return t;
}

bool state_is_finite(const system::Vector& y) {
  return y.allFinite();
}

/// The paper kinematics' rotation limit at (t, y) (Structure::kinematics_limit_violation);
/// empty at once for the relative kinematics, without computing the poses after every step.
std::string kinematics_limit(const system::DynamicSystem& sys, double t, const double* y,
                             system::DynamicWorkspace& w) {
  if (sys.structure().kinematics() != elements::Kinematics::kPaper) return {};
  sys.evaluate_motion(t, y, w);
  return sys.structure().kinematics_limit_violation(w.poses);
}

/// t within this fraction of t_end counts as t_end (fixed steps' accumulated round-off).
constexpr double kEndRoundOff = 1e-12;

}  // namespace

DynamicSettings dynamic_settings(const model::Model& model) {
  DynamicSettings s;
  s.t_end = model.analysis.t_end;
  s.rtol = model.analysis.rtol;
  s.atol = model.analysis.atol;
  s.max_step = model.analysis.max_step;
  s.output_every = model.output.every.value_or(model.analysis.t_end / 100.0);
  s.integrator =
      model.analysis.integrator == "esdirk" ? TimeIntegrator::kEsdirk : TimeIntegrator::kVerner;
  s.automatic = model.analysis.integrator == "auto";
  s.fixed_step = model.analysis.step;
  s.max_steps = model.analysis.max_steps;
  return s;
}

system::StateOrder state_order(const DynamicSettings& settings) {
  return settings.integrator == TimeIntegrator::kEsdirk ? system::StateOrder::kBandwidth
                                                        : system::StateOrder::kNodes;
}

DynamicReport solve_dynamic(system::DynamicSystem& sys, const DynamicSettings& settings,
                            const DynamicObserver& observer, const DynamicProgress& progress) {
  DynamicReport report;
  system::Vector y;
  sys.initial_state(y);
  system::DynamicWorkspace workspace = sys.make_workspace();
  system::Vector scale;
  sys.state_scales(scale);
  RhsData data{.sys = &sys, .workspace = &workspace, .scale = &scale};
  const bool implicit = settings.integrator == TimeIntegrator::kEsdirk;
  std::unique_ptr<Stepper> stepper;
  // implicit steps: flexdyn's own stepping, whose error test does not chase the damped modes
  // (docs/dynamics.md, "Adaptive steps") and whose Newton takes fewer iterations
  if (implicit)
    stepper = std::make_unique<EsdirkStepper>(y, data, settings);
  else
    stepper = std::make_unique<ArkodeStepper>(y, data, settings);

  const long outputs =
      std::max(1L, static_cast<long>(std::ceil(settings.t_end / settings.output_every - 1e-9)));
  auto output_time = [&](long k) {
    return k >= outputs ? settings.t_end : static_cast<double>(k) * settings.output_every;
  };
  system::Vector y_out(y.size());
  const bool joints = sys.structure().constraint_count() > 0;
  // an output state on the joints' constraints: the interpolant between steps is not
  auto observe = [&](double t_out, system::Vector& state) {
    if (joints) {
      sys.project(t_out, state.data(), workspace);
      const auto v = sys.constraint_violation(t_out, state.data(), workspace);
      report.constraint_violation.position =
          std::max(report.constraint_violation.position, v.position);
      report.constraint_violation.velocity =
          std::max(report.constraint_violation.velocity, v.velocity);
    }
    if (observer) observer(t_out, state);
  };
  if (joints) {
    // the initial state as given may miss the constraints by round-off (or a velocity the
    // joints do not allow): projected once, so that the run starts on them
    if (sys.project(0.0, y.data(), workspace).projected) stepper->restart(0.0);
  }
  observe(0.0, y);
  long next = 1;
  double t = 0.0;
  auto last_progress = std::chrono::steady_clock::now();
  // Fixed steps that do not divide t_end exactly in binary leave t a few ulps short of it;
  // that remainder is not worth a step (for an implicit method a whole Newton solve).
  const double t_done = settings.t_end * (1.0 - kEndRoundOff);
  while (t < t_done) {
    if (settings.interrupt != nullptr && settings.interrupt->load(std::memory_order_relaxed)) {
      report.ok = false;
      report.interrupted = true;
      report.message = fmt::format("interrupted at t = {} of t_end = {}", t, settings.t_end);
      break;
    }
    const std::optional<std::string> failure = stepper->step(settings.t_end, t);
    report.steps = stepper->steps();
    if (failure) {
      report.ok = false;
      report.message = *failure;
      break;
    }
    if (!state_is_finite(y)) {
      report.ok = false;
      report.message = fmt::format("the state became non-finite at t = {}", t);
      break;
    }
    if (const std::string limit = kinematics_limit(sys, t, y.data(), workspace); !limit.empty()) {
      report.ok = false;
      report.message = fmt::format("at t = {}: {}", t, limit);
      break;
    }
    const double t_covered = t >= t_done ? settings.t_end : t;  // the outputs now due
    while (next <= outputs && output_time(next) <= t_covered * (1.0 + 1e-14)) {
      const double t_out = std::min(output_time(next), t);
      stepper->output(t_out, y_out.data());
      observe(output_time(next), y_out);
      ++next;
    }
    if (report.steps >= settings.max_steps && t < t_done) {  // the last step may reach t_end
      report.ok = false;
      report.message = fmt::format(
          "too many steps: the limit max_steps = {} was reached at t = {} of t_end = {}; raise "
          "max_steps in the analysis to go on",
          settings.max_steps, t, settings.t_end);
      break;
    }
    const long switches_before = sys.parameter_switches();
    bool projected = false;
    if (joints) {
      const auto v = sys.project(t, y.data(), workspace);
      report.constraint_drift.position = std::max(report.constraint_drift.position, v.position);
      report.constraint_drift.velocity = std::max(report.constraint_drift.velocity, v.velocity);
      if (v.projected) ++report.projections;
      projected = v.projected;
      if (!v.restored) {
        report.ok = false;
        report.message = fmt::format(
            "at t = {}: the step left the joints by {:.3g} (positions) and {:.3g} (velocities), "
            "more than a projection can restore ({:.3g} and {:.3g} left); a drive or prescribed "
            "motion that jumps, or a step too long for the motion: smooth the drive or lower "
            "max_step",
            t, v.position, v.velocity, v.left_position, v.left_velocity);
        break;
      }
      sys.update_joint_references(t, y.data(), workspace);
    }
    if (sys.rebase_if_needed(y.data())) {
      if (sys.parameter_switches() == switches_before) ++report.rebases;
      stepper->restart(t);  // the parameters' meaning changed: the step's history is void
    } else if (projected) {
      stepper->resume_projected(t);
    }
    if (progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(200)) {
        progress(t, report.steps);
        last_progress = now;
      }
    }
  }
  report.t_reached = report.ok && t >= t_done ? settings.t_end : t;
  report.parameter_switches = sys.parameter_switches();
  stepper->add_statistics(report);
  if (report.ok) {
    report.message = fmt::format("{} steps ({} rejected), {} right-hand sides", report.steps,
                                 report.rejected_steps, report.rhs_evaluations);
    if (implicit)
      report.message += fmt::format(", {} Newton iterations, {} Jacobians",
                                    report.newton_iterations, report.jacobian_evaluations);
    if (report.split_steps > 0)
      report.message +=
          fmt::format(", {} steps split where Newton failed on the whole step", report.split_steps);
  }
  return report;
}

}  // namespace flexdyn::solvers
