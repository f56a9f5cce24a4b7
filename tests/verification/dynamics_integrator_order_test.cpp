// Observed order of the time integrator: ARKODE's explicit Verner 6(5) pair (ARKODE_VERNER_8_5_6,
// which advances the 6th-order solution and estimates its error with the embedded 5th-order
// one; the paper's IMSL DIVPRK is the same family). Errors are measured against a reference
// run at rtol 1e-13:
// - tolerance sweep on a small vibrating cantilever: rtol = 1e-5 ... 1e-8 (atol = 1e-3 rtol);
//   the step follows h ~ tol^(1/6) (5th-order error estimate) and the global error h^6 ~ tol,
//   so the error against the number of right-hand sides N falls as N^-6;
// - fixed steps (max_step = h with a tolerance that never binds) on the same beam and on the
//   torque-free rigid body of REFERENCE.md 4: the global error falls as h^6.
// Each log-log slope must lie in [4, 7.5] (a band around the method's order 6: it rejects a
// 3rd-order result and admits the pre-asymptotic scatter of an adaptive sweep).
//
// Found with these tests (and in tests/solvers/dynamic_solver_test.cpp): the ERKStep of this
// build (SUNDIALS 6.4.1) treats every table whose last node is c = 1 as first-same-as-last
// (sundials issue #311, fixed upstream since) and started each step from the derivative of
// Verner's last stage, which is not f(t_n+1, y_n+1): the observed order was 3 (fixed steps:
// error ratio 7.8 per halving). The adapter now steps with ARKStep. See docs/dynamics.md.
//
// Also here: the error test's weights take each node vector by its length, so a spinning rod
// takes the same steps in turned axes (docs/dynamics.md, "The integrator").

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"
#include "dynamics_models.hpp"

namespace flexdyn::dynamics_verification {
namespace {

constexpr double kSlopeLow = 4.0, kSlopeHigh = 7.5;

std::string tolerances(double rtol, double atol, double max_step) {
  return "rtol: " + num(rtol) + ", atol: " + num(atol) + ", max_step: " + num(max_step);
}

/// The soft cantilever of dynamics_models.hpp with tolerances and max_step.
std::string beam_yaml(double t_end, double rtol, double atol, double max_step) {
  return soft_cantilever_yaml(t_end, tolerances(rtol, atol, max_step));
}

/// The rigid body of dynamics_models.hpp with tolerances and max_step.
std::string body_yaml(double t_end, double rtol, double atol, double max_step) {
  return intermediate_axis_body_yaml(t_end, tolerances(rtol, atol, max_step));
}

constexpr double kReferenceRtol = 1e-13, kReferenceAtol = 1e-16;

TEST(DynamicsIntegratorOrder, ToleranceSweepOnSmallBeam) {
  constexpr double kTEnd = 5.0, kNoMaxStep = 1e3;
  const DynamicRun ref =
      integrate_yaml(beam_yaml(kTEnd, kReferenceRtol, kReferenceAtol, kNoMaxStep), "ref.yaml");
  ASSERT_TRUE(ref.report.ok);
  std::vector<double> log_n, log_e;
  std::printf("[measured] small beam tolerance sweep:");
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8}) {
    const DynamicRun run =
        integrate_yaml(beam_yaml(kTEnd, rtol, 1e-3 * rtol, kNoMaxStep), "sweep.yaml");
    ASSERT_TRUE(run.report.ok);
    const double e = final_state_error(run, ref, run.node("tip"));
    log_n.push_back(std::log(static_cast<double>(run.report.rhs_evaluations)));
    log_e.push_back(std::log(e));
    std::printf(" rtol %g: %ld rhs, error %.2e;", rtol, run.report.rhs_evaluations, e);
  }
  const double p = -slope(log_n, log_e);
  std::printf(" slope -%.2f\n", p);
  EXPECT_GT(p, kSlopeLow);
  EXPECT_LT(p, kSlopeHigh);
}

/// Fixed-step order: max_step = h, tolerances so loose that the error test passes every step.
void fixed_step_study(const std::string& what,
                      const std::function<std::string(double, double, double, double)>& yaml,
                      const std::string& node, double t_end, const std::vector<double>& steps) {
  constexpr double kLooseTolerance = 1e-1;
  const DynamicRun ref = integrate_yaml(yaml(t_end, kReferenceRtol, kReferenceAtol, t_end), "r");
  ASSERT_TRUE(ref.report.ok);
  std::vector<double> log_h, log_e;
  std::printf("[measured] %s fixed steps:", what.c_str());
  for (double h : steps) {
    const DynamicRun run = integrate_yaml(yaml(t_end, kLooseTolerance, kLooseTolerance, h), "h");
    ASSERT_TRUE(run.report.ok);
    // every step of length h but the first few, while ARKODE's first step grows to h
    EXPECT_LE(run.report.steps, std::lround(t_end / h) + 10) << h;
    EXPECT_EQ(run.report.rejected_steps, 0) << h;
    const double e = final_state_error(run, ref, run.node(node));
    log_h.push_back(std::log(h));
    log_e.push_back(std::log(e));
    std::printf(" h %g: %ld steps, error %.2e;", h, run.report.steps, e);
  }
  const double p = slope(log_h, log_e);
  std::printf(" slope %.2f\n", p);
  EXPECT_GT(p, kSlopeLow);
  EXPECT_LT(p, kSlopeHigh);
}

TEST(DynamicsIntegratorOrder, FixedStepsOnSmallBeam) {
  fixed_step_study("small beam", beam_yaml, "tip", 2.0, {0.04, 0.02, 0.01, 0.005});
}

TEST(DynamicsIntegratorOrder, FixedStepsOnRigidBody) {
  // h = 0.4 ... 0.05 (omega h = 0.4 ... 0.05): error 1e-7 ... 1e-12, above round-off
  fixed_step_study("rigid body", body_yaml, "body", 2.0, {0.4, 0.2, 0.1, 0.05});
}

TEST(DynamicsIntegratorOrder, StepsDoNotDependOnTheAxesTheModelIsWrittenIn) {
  // ARKODE's own weights took rtol of each entry: measured 41 103 steps for the spinning rod of
  // dynamics_models.hpp along x, 35 238 turned 50 degrees about (1, 1, 1). With the weights of
  // each vector's length: 30 422 and 30 860 (30 376 with a turn matrix rounded otherwise: the
  // scatter of the step sequence), and the same motion to 3.2e-10 of its displacement.
  const TurnedRodRuns runs = turned_rod_runs("integrator: verner");
  ASSERT_TRUE(runs.along_x.report.ok && runs.turned.report.ok);
  const long steps = runs.along_x.report.steps, turned_steps = runs.turned.report.steps;
  std::printf(
      "[measured] spinning rod, verner: along x %ld steps, turned %ld; turned back %.2e "
      "from along x\n",
      steps, turned_steps, runs.objectivity);
  EXPECT_LT(std::abs(turned_steps - steps), 0.05 * steps);
  EXPECT_LT(runs.objectivity, 1e-4);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
