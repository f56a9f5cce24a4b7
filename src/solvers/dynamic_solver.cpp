#include "flexdyn/solvers/dynamic_solver.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_erk.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <chrono>
#include <cmath>

namespace flexdyn::solvers {

namespace {

struct RhsData {
  system::DynamicSystem* sys;
  system::DynamicWorkspace* workspace;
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

/// Owns the SUNDIALS objects of one integration.
class Integrator {
 public:
  Integrator(system::Vector& y0, RhsData& data) {
    SUNContext_Create(nullptr, &ctx_);
    y_ = N_VMake_Serial(static_cast<sunindextype>(y0.size()), y0.data(), ctx_);
    // fused vector operations: the stage combinations of an 8-stage method in one pass each
    // (without them N_VLinearCombination falls back to repeated linear sums)
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    out_ = N_VNew_Serial(static_cast<sunindextype>(y0.size()), ctx_);
    // ARKStep with an explicit table only, not ERKStep: in SUNDIALS 6.4.1 (Debian 12) ERKStep
    // takes a table with c_s = 1 for first-same-as-last (sundials issue #311, fixed upstream by
    // PR #324) and advances ARKODE_VERNER_8_5_6 at order ~3.3 instead of 6 (fixed steps on
    // y' = y cos t: error ratio 10 per halving, 64 through ARKStep or by hand).
    // tests/solvers/dynamic_solver_test.cpp guards the order; verner_fsal_table() below fixes
    // the dense output as well.
    mem_ = ARKStepCreate(rhs_callback, nullptr, 0.0, y_, ctx_);
    ARKStepSetUserData(mem_, &data);
  }
  ~Integrator() {
    ARKStepFree(&mem_);
    N_VDestroy(out_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  void* mem() const { return mem_; }
  N_Vector y() const { return y_; }
  N_Vector out() const { return out_; }

 private:
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector out_ = nullptr;
  void* mem_ = nullptr;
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

}  // namespace

DynamicSettings dynamic_settings(const model::Model& model) {
  DynamicSettings s;
  s.t_end = model.analysis.t_end;
  s.rtol = model.analysis.rtol;
  s.atol = model.analysis.atol;
  s.max_step = model.analysis.max_step;
  s.output_every = model.output.every.value_or(model.analysis.t_end / 100.0);
  return s;
}

DynamicReport solve_dynamic(system::DynamicSystem& sys, const DynamicSettings& settings,
                            const DynamicObserver& observer, const DynamicProgress& progress) {
  DynamicReport report;
  system::Vector y;
  sys.initial_state(y);
  system::DynamicWorkspace workspace = sys.make_workspace();
  RhsData data{&sys, &workspace};
  Integrator integ(y, data);
  void* mem = integ.mem();
  ARKodeButcherTable table = verner_fsal_table();
  ARKStepSetTables(mem, table->q, table->p, nullptr, table);  // ARKODE copies the table
  ARKodeButcherTable_Free(table);
  ARKStepSStolerances(mem, settings.rtol, settings.atol);
  if (settings.max_step) ARKStepSetMaxStep(mem, *settings.max_step);
  ARKStepSetStopTime(mem, settings.t_end);
  ARKStepSetMaxNumSteps(mem, 0);    // one step per call (ARK_ONE_STEP): the default is ample
  ARKStepSetErrFile(mem, nullptr);  // no ARKODE messages: flexdyn reports one line itself

  const long outputs =
      std::max(1L, static_cast<long>(std::ceil(settings.t_end / settings.output_every - 1e-9)));
  auto output_time = [&](long k) {
    return k >= outputs ? settings.t_end : static_cast<double>(k) * settings.output_every;
  };
  system::Vector y_out(y.size());
  if (observer) observer(0.0, y);
  long next = 1;
  double t = 0.0;
  auto last_progress = std::chrono::steady_clock::now();
  while (t < settings.t_end) {
    const int flag = ARKStepEvolve(mem, settings.t_end, integ.y(), &t, ARK_ONE_STEP);
    ARKStepGetNumSteps(mem, &report.steps);
    if (flag < 0) {
      report.ok = false;
      report.message = failure_reason(flag, t);
      break;
    }
    if (!state_is_finite(y)) {
      report.ok = false;
      report.message = fmt::format("the state became non-finite at t = {}", t);
      break;
    }
    sys.evaluate_motion(t, y.data(), workspace);
    if (const std::string limit = sys.structure().kinematics_limit_violation(workspace.poses);
        !limit.empty()) {
      report.ok = false;
      report.message = fmt::format("at t = {}: {}", t, limit);
      break;
    }
    while (next <= outputs && output_time(next) <= t * (1.0 + 1e-14)) {
      const double t_out = std::min(output_time(next), t);
      ARKStepGetDky(mem, t_out, 0, integ.out());
      std::copy(N_VGetArrayPointer(integ.out()), N_VGetArrayPointer(integ.out()) + y_out.size(),
                y_out.data());
      if (observer) observer(output_time(next), y_out);
      ++next;
    }
    if (report.steps >= settings.max_steps) {
      report.ok = false;
      report.message = fmt::format("too many steps: {} steps reached t = {} of {}", report.steps, t,
                                   settings.t_end);
      break;
    }
    if (sys.rebase_if_needed(y.data())) {
      ARKStepReset(mem, t, integ.y());
      ARKStepSetStopTime(mem, settings.t_end);  // a reset clears the stop time
      ++report.rebases;
    }
    if (progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(200)) {
        progress(t, report.steps);
        last_progress = now;
      }
    }
  }
  report.t_reached = t;
  long attempts = 0, fails = 0, nfe = 0;
  ARKStepGetNumStepAttempts(mem, &attempts);
  ARKStepGetNumErrTestFails(mem, &fails);
  long nfi = 0;
  ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
  report.rejected_steps = fails;
  report.rhs_evaluations = nfe;
  if (report.ok)
    report.message = fmt::format("{} steps ({} rejected), {} right-hand sides", report.steps,
                                 report.rejected_steps, report.rhs_evaluations);
  return report;
}

}  // namespace flexdyn::solvers
