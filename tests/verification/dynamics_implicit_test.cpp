// The implicit integrator, `analysis: {integrator: esdirk}`: ESDIRK4(3)6L[2]SA
// (ARKODE_ESDIRK436L2SA_6_3_4; Kennedy & Carpenter, Appl. Numer. Math. 146, 2019: order 4,
// embedded order 3, L-stable, stiffly accurate, stage order 2): adaptive and fixed (`step:`)
// steps stepped by src/solvers/esdirk.cpp, on the exact sparse Jacobian (with or without
// joints) or (`inertia: paper`) on difference quotients. Checks:
// - observed order with fixed steps on the smooth problems of dynamics_integrator_order_test.cpp
//   (soft 2-element cantilever, torque-free rigid body), references from tight Verner runs;
// - stiffness: the steel cantilever under gravity with steps ~80 times its explicit stable step
//   takes exactly t_end / step steps, agrees with a Verner run, and converges as the step halves;
// - energy: a resolved undamped motion (the flexible pendulum of
//   dynamics_gravity_energy_test.cpp) keeps kinetic + strain - work to the tolerance; fixed large
//   steps on the steel cantilever lose a little energy (the numerical damping of the unresolved
//   modes that L-stability means), never gain it;
// - the bandwidth-reducing state order (StateOrder::kBandwidth) gives the results of the model's
//   order with a far narrower Jacobian band;
// - adaptive steps on the steel cantilever of the order of the hand-picked fixed step, and
//   the same steps for a spinning rod written in turned axes;
// - the right-angle cantilever of REFERENCE.md section 6 matches the published peaks;
// - a fixed step too large for Newton is done in substeps, also with joints (the boom of
//   examples/deployable_boom.yaml); one far too large (failing even in
//   substeps of 1/16) exits 1 with the advice to reduce `step`.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dynamics_helpers.hpp"
#include "dynamics_models.hpp"

namespace flexdyn::dynamics_verification {
namespace {

using solvers::TimeIntegrator;

// ---------------------------------------------------------------------------------------------
// Observed order with fixed steps

// The models: soft_cantilever_yaml and intermediate_axis_body_yaml (dynamics_models.hpp), as in
// dynamics_integrator_order_test.cpp, with `analysis` the integrator, tolerances and step.

std::string fixed_step(double h, double newton_rtol) {
  return "integrator: esdirk, step: " + num(h) + ", rtol: " + num(newton_rtol) +
         ", atol: " + num(1e-3 * newton_rtol);
}

/// Log-log slope of the final error against the fixed step h.
double observed_order(const std::string& what,
                      const std::function<std::string(double, const std::string&)>& yaml,
                      const std::string& node, double t_end, const std::vector<double>& steps,
                      double newton_rtol) {
  const DynamicRun ref =
      integrate_yaml(yaml(t_end, "rtol: 1.0e-13, atol: 1.0e-16"), "reference.yaml");
  EXPECT_TRUE(ref.report.ok) << ref.report.message;
  std::vector<double> log_h, log_e;
  std::printf("[measured] %s, esdirk fixed steps:", what.c_str());
  for (double h : steps) {
    const DynamicRun run = integrate_yaml(yaml(t_end, fixed_step(h, newton_rtol)), "h.yaml");
    EXPECT_TRUE(run.report.ok) << run.report.message;
    if (!run.report.ok) return std::nan("");
    EXPECT_EQ(run.report.steps, std::lround(t_end / h)) << h;  // no error control
    const double e = final_state_error(run, ref, run.node(node));
    log_h.push_back(std::log(h));
    log_e.push_back(std::log(e));
    std::printf(" h %g: %ld steps, %ld Newton, error %.2e;", h, run.report.steps,
                run.report.newton_iterations, e);
  }
  const double p = slope(log_h, log_e);
  std::printf(" slope %.2f\n", p);
  return p;
}

// The method's order is 4; the band rejects order 3 and admits pre-asymptotic scatter.
constexpr double kOrderLow = 3.5, kOrderHigh = 5.0;

// With `step`, rtol and atol set only Newton's stopping test (corrections below 0.1 of
// rtol |y| + atol): rtol 1e-10 keeps that far below the smallest error measured (7.7e-10).
constexpr double kNewtonRtol = 1e-10;

// Measured: small beam, h = 0.04 ... 0.005, errors 7.6e-3, 4.9e-4, 3.1e-5, 1.9e-6, slope 3.99;
// rigid body, h = 0.4 ... 0.05, errors 3.1e-6, 2.0e-7, 1.2e-8, 7.7e-10, slope 4.00. Both smooth
// and non-stiff, so stage order 2 costs nothing: the full order 4.
TEST(DynamicsImplicit, FixedStepOrderOnSmallBeam) {
  const double p = observed_order("small beam", soft_cantilever_yaml, "tip", 2.0,
                                  {0.04, 0.02, 0.01, 0.005}, kNewtonRtol);
  EXPECT_GT(p, kOrderLow);
  EXPECT_LT(p, kOrderHigh);
}

TEST(DynamicsImplicit, FixedStepOrderOnRigidBody) {
  const double p = observed_order("rigid body", intermediate_axis_body_yaml, "body", 2.0,
                                  {0.4, 0.2, 0.1, 0.05}, kNewtonRtol);
  EXPECT_GT(p, kOrderLow);
  EXPECT_LT(p, kOrderHigh);
}

// Fixed steps whose sum misses t_end by round-off: 2000 steps of 5e-4 add up to 1 - 5e-14 (the
// binary 5e-4 is inexact). That remainder counts as t_end (kEndRoundOff in dynamic_solver.cpp):
// no extra step of ~1e-14, and the last output is at t_end. Before, this run took 2001 steps.
TEST(DynamicsImplicit, FixedStepsEndAtTEndWithoutARoundOffStep) {
  for (const std::string integrator : {"esdirk", "verner"}) {
    const DynamicRun run = integrate_yaml(
        intermediate_axis_body_yaml(1.0, "integrator: " + integrator + ", step: 5.0e-4"),
        "fixed_step_end.yaml");
    ASSERT_TRUE(run.report.ok) << run.report.message;
    EXPECT_EQ(run.report.steps, 2000) << integrator;
    EXPECT_EQ(run.report.t_reached, 1.0) << integrator;
    EXPECT_EQ(run.time(run.size() - 1), 1.0) << integrator;
  }
}

// ---------------------------------------------------------------------------------------------
// A stiff model: the steel cantilever under gravity

/// The 1 m steel cantilever (E 2.1e11, nu 0.3, rho 7850, circle radius 0.01) clamped at the root,
/// released straight under gravity, `elements` elements; output every 0.01 s.
std::string steel_yaml(int elements, double t_end, const std::string& analysis) {
  std::ostringstream y;
  y << "title: steel cantilever under gravity\n"
    << "analysis: {type: dynamic, t_end: " << num(t_end) << ", " << analysis << "}\n"
    << "gravity: [0, 0, -9.81]\n"
    << "sections:\n"
    << "  - {id: rod, material: {E: 2.1e11, nu: 0.3, rho: 7850}, shape: {circle: {radius: "
       "0.01}}}\n"
    << "nodes:\n"
    << "  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [1, 0, 0]}\n"
    << "members:\n"
    << "  - {id: m, section: rod, from: root, to: tip, elements: " << elements << "}\n"
    << "supports:\n  - {node: root, fix: all}\n"
    << "output: {every: 0.01, elements: none, vtk: false}\n";
  return y.str();
}

// 8 elements: the highest element frequency is ~1.0e5 rad/s, the explicit stable step ~1.3e-5 s
// (flexdyn run prints it; Verner takes ~18000 steps to t = 0.2, ~0.5 s), so step 1e-3 is ~80
// explicit stable steps while the first bending mode (14.5 Hz, period 0.069 s) has ~70 steps per
// period. 16 elements tell the same story at 4 times the cost of the Verner reference.
constexpr int kSteelElements = 8;
constexpr double kSteelTEnd = 0.2;
constexpr double kExplicitStabilityBound = 1.3;  // src/app/run.cpp: Verner's step * omega_max

std::vector<double> tip_uz(const DynamicRun& run) {
  std::vector<double> uz;
  const int tip = run.node("tip");
  for (std::size_t k = 0; k < run.size(); ++k) uz.push_back(run.at(k, tip).displacement.z());
  return uz;
}

/// Largest difference of the tip u_z over the output times, relative to the largest |u_z|.
double uz_difference(const DynamicRun& run, const DynamicRun& ref) {
  const std::vector<double> a = tip_uz(run), b = tip_uz(ref);
  EXPECT_EQ(a.size(), b.size());
  double diff = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    diff = std::max(diff, std::abs(a[k] - b[k]));
    scale = std::max(scale, std::abs(b[k]));
  }
  return diff / scale;
}

const DynamicRun& steel_verner_reference() {
  static const DynamicRun ref = integrate_yaml(
      steel_yaml(kSteelElements, kSteelTEnd, "integrator: verner"), "steel_verner.yaml");
  return ref;
}

TEST(DynamicsImplicit, StiffCantileverTakesLargeStepsAndConverges) {
  const DynamicRun& ref = steel_verner_reference();
  ASSERT_TRUE(ref.report.ok) << ref.report.message;
  const double omega_max = ref.system->highest_frequency_estimate();
  std::printf(
      "[measured] steel cantilever, %d elements, to t = %g: omega_max %.3g rad/s, "
      "explicit stable step %.3g s; verner %ld steps, %.2f s\n",
      kSteelElements, kSteelTEnd, omega_max, kExplicitStabilityBound / omega_max, ref.report.steps,
      ref.seconds);
  std::vector<double> differences;
  for (double h : {1.0e-3, 5.0e-4, 2.5e-4}) {
    const DynamicRun run = integrate_yaml(
        steel_yaml(kSteelElements, kSteelTEnd, "integrator: esdirk, step: " + num(h)),
        "steel_esdirk.yaml");
    ASSERT_TRUE(run.report.ok) << run.report.message;
    const double d = uz_difference(run, ref);
    differences.push_back(d);
    std::printf(
        "[measured]   esdirk step %g (%.0f explicit stable steps): %ld steps, %ld Newton "
        "iterations, %ld Jacobians, %.2f s; tip u_z vs verner %.3e of max |u_z|, at t_end "
        "%.3e vs %.3e\n",
        h, h * omega_max / kExplicitStabilityBound, run.report.steps, run.report.newton_iterations,
        run.report.jacobian_evaluations, run.seconds, d, tip_uz(run).back(), tip_uz(ref).back());
    // no stability limit: exactly t_end / step steps, none rejected (no error test)
    EXPECT_EQ(run.report.steps, std::lround(kSteelTEnd / h)) << h;
    EXPECT_EQ(run.report.rejected_steps, 0) << h;
  }
  // Agreement at step 1e-3: measured 5.6e-4 of the largest |u_z| (3.6 mm), the size of a 4th-order
  // phase error of the first mode, omega_1 t (h omega_1)^4 = 1.3e-3 at h omega_1 = 0.09 over
  // t = 0.2 (times the method's error constant); the tolerance is twice the measured value.
  constexpr double kAgreement = 1.0e-3;
  EXPECT_LT(differences[0], kAgreement);
  // Convergence: measured ratios 3.9 and 5.4 per halving (8.2 for 2.5e-4 -> 1.25e-4), below the
  // asymptotic 2^4 = 16 and growing as the step shrinks: h omega_max is still 100 ... 25, where a
  // method of stage order 2 shows order reduction and where Verner's reference keeps the barely
  // excited high modes that esdirk damps. At least 3 per halving: clearly converging.
  constexpr double kMinimumRatio = 3.0;
  for (std::size_t k = 1; k < differences.size(); ++k)
    EXPECT_GT(differences[k - 1], kMinimumRatio * differences[k]) << k;
}

TEST(DynamicsImplicit, AdaptiveStepsOnTheStiffCantileverAreOfTheFixedStepsOrder) {
  // With no `step` the error test must not chase the axial and shear modes (up to 1e5 rad/s
  // here) that the sudden gravity excites and the L-stable method damps: the estimate filtered
  // by (I - h gamma J)^-1 and measured on the configuration (docs/dynamics.md). Before, ARKStep's
  // adaptive esdirk took ~1.3e-5 s steps here, those of the explicit method (32 106 steps to
  // t = 0.2 with 16 elements). Measured: 583 steps, 3.4e-4 s on average, 4.6e-5 from Verner.
  const DynamicRun& ref = steel_verner_reference();
  ASSERT_TRUE(ref.report.ok) << ref.report.message;
  const DynamicRun run =
      integrate_yaml(steel_yaml(kSteelElements, kSteelTEnd, "integrator: esdirk"), "steel.yaml");
  ASSERT_TRUE(run.report.ok) << run.report.message;
  const double d = uz_difference(run, ref);
  std::printf(
      "[measured] steel cantilever, %d elements, adaptive esdirk: %s; mean step %.3g s, tip u_z "
      "vs verner %.3e of max |u_z|\n",
      kSteelElements, run.report.message.c_str(), kSteelTEnd / run.report.steps, d);
  // of the order of the hand-picked 1e-3: a mean step above 2e-4 (1000 steps to t = 0.2), and
  // as accurate as the fixed step 1e-3 (kAgreement above)
  EXPECT_LT(run.report.steps, 1000);
  EXPECT_LT(d, 1.0e-3);
}

TEST(DynamicsImplicit, AdaptiveStepsDoNotDependOnTheAxesTheModelIsWrittenIn) {
  // The error test takes rtol of a displacement's and a rotation vector's length, not of each
  // component (docs/dynamics.md, "The implicit integrator", item 3). Per component, the rod
  // along x spinning about z had a rotation vector p_x of second order (p_y p_z) held to atol
  // alone: measured 16 177 steps, and 678 for the same rod turned 50 degrees about (1, 1, 1).
  // By length: 443 and 471 steps, the rod along x 2.0e-5 from the reference below.
  const TurnedRodRuns runs = turned_rod_runs("integrator: esdirk");
  // the implicit integrator at tolerances 1000 times tighter (27 452 steps, about 1 s): 7e-7
  // from verner at rtol 1e-10, atol 1e-13 (3.3 s)
  const DynamicRun ref = integrate_yaml(
      spinning_rod_yaml(Mat3::Identity(), "integrator: esdirk, rtol: 1.0e-9, atol: 1.0e-12"),
      "rod_reference.yaml");
  ASSERT_TRUE(runs.along_x.report.ok && runs.turned.report.ok);
  ASSERT_TRUE(ref.report.ok) << ref.report.message;
  const long steps = runs.along_x.report.steps, turned_steps = runs.turned.report.steps;
  const double error = turned_back_difference(ref, runs.along_x, Mat3::Identity());
  std::printf(
      "[measured] spinning rod, adaptive esdirk: along x %ld steps, turned %ld steps; along x "
      "%.2e from the reference; turned back %.2e from along x\n",
      steps, turned_steps, error, runs.objectivity);
  // the same motion written in other axes: the same step count but for the scatter of the
  // step sequence (7 % measured)
  EXPECT_LT(std::abs(turned_steps - steps), 0.15 * steps);
  EXPECT_LT(runs.objectivity, 1e-4);
  EXPECT_LT(error, 1e-3);  // auto's promise at the default tolerances
}

// ---------------------------------------------------------------------------------------------
// Energy

/// The flexible pendulum of dynamics_gravity_energy_test.cpp (flexible_pendulum_yaml,
/// dynamics_models.hpp): pinned (translations fixed), four elements and an end mass, released
/// horizontal under gravity; undamped, conserving inertia.
std::string pendulum_yaml(const std::string& analysis) {
  return flexible_pendulum_yaml("[0, 0, -9.81]", analysis);
}

struct EnergyHistory {
  double kinetic_max = 0.0;
  double drift_max = 0.0;     // max |total - total(0)|
  double drift_last = 0.0;    // total(t_end) - total(0)
  double largest_rise = 0.0;  // largest increase between two output times
};

/// energy.csv's total = kinetic + strain - W (MODEL_FORMAT.md) over the output times.
EnergyHistory energy_history(const DynamicRun& run) {
  EnergyHistory h;
  const double total0 = run.energy(0).total();
  for (std::size_t k = 0; k < run.size(); ++k) {
    const double d = run.energy(k).total() - total0;
    h.kinetic_max = std::max(h.kinetic_max, run.energy(k).kinetic);
    h.drift_max = std::max(h.drift_max, std::abs(d));
    if (k > 0)
      h.largest_rise = std::max(h.largest_rise, run.energy(k).total() - run.energy(k - 1).total());
  }
  h.drift_last = run.energy(run.size() - 1).total() - total0;
  return h;
}

TEST(DynamicsImplicit, ResolvedPendulumKeepsItsEnergyToTheTolerance) {
  // The semi-discrete equations conserve the total (dynamics_gravity_energy_test.cpp); the drift
  // is integration error. Adaptive esdirk tests the error of the configuration only
  // (docs/dynamics.md, "Adaptive steps"), which weighs the beam's fast bending by its
  // displacement rather than its velocity: the drift follows the tolerance, about 3 rtol of the
  // largest kinetic energy. Measured at rtol 1e-6: 3.8e-6, at 1e-8: 2.9e-8 (the error test on the
  // whole state, which resolves the fast bending, gave 8.3e-8 at 1e-6 with 7.5 times the steps).
  std::vector<double> drift;
  for (const double rtol : {1e-6, 1e-8}) {
    const DynamicRun run = integrate_yaml(
        pendulum_yaml("integrator: esdirk, rtol: " + num(rtol) + ", atol: " + num(1e-3 * rtol)),
        "pendulum.yaml");
    ASSERT_TRUE(run.report.ok) << run.report.message;
    const EnergyHistory e = energy_history(run);
    std::printf(
        "[measured] pendulum, esdirk adaptive (rtol %g): %s, %.2f s; max kinetic %.4g, max "
        "|total drift| %.3e (%.2e of max kinetic), at t_end %.3e\n",
        rtol, run.report.message.c_str(), run.seconds, e.kinetic_max, e.drift_max,
        e.drift_max / e.kinetic_max, e.drift_last);
    drift.push_back(e.drift_max / e.kinetic_max);
  }
  // within ten times rtol at rtol 1e-6, and a hundred times tighter control at least ten times
  // smaller: the error control holds the drift
  EXPECT_LT(drift[0], 10.0 * 1e-6);
  EXPECT_LT(drift[1], 0.1 * drift[0]);
}

TEST(DynamicsImplicit, LargeStepsDampTheUnresolvedModes) {
  // Verner resolves every mode: the semi-discrete model keeps its total to round-off (measured
  // 6.3e-12 J, 7e-10 of the largest kinetic energy).
  const EnergyHistory verner = energy_history(steel_verner_reference());
  std::printf("[measured] steel cantilever, verner: max kinetic %.4g, total drift at t_end %.3e\n",
              verner.kinetic_max, verner.drift_last);
  // Round-off of the total: ten times Verner's whole drift.
  const double round_off = 1e-8 * verner.kinetic_max;
  EXPECT_LT(verner.drift_max, round_off);
  std::vector<double> losses;
  for (double h : {1.0e-3, 2.5e-4}) {
    const DynamicRun run = integrate_yaml(
        steel_yaml(kSteelElements, kSteelTEnd, "integrator: esdirk, step: " + num(h)),
        "steel_esdirk.yaml");
    ASSERT_TRUE(run.report.ok) << run.report.message;
    const EnergyHistory e = energy_history(run);
    std::printf(
        "[measured] steel cantilever, esdirk step %g: max kinetic %.4g, total at t_end "
        "%.3e (%.2e of max kinetic), largest rise between outputs %.3e\n",
        h, e.kinetic_max, e.drift_last, e.drift_last / e.kinetic_max, e.largest_rise);
    // Numerical damping: the total never rises (an A-stable method amplifies no mode of this
    // nearly linear motion) and ends below its start. Measured: no rise at all; -6.1e-5 (step 1e-3)
    // and -2.3e-6 (step 2.5e-4) of the largest kinetic energy.
    EXPECT_LT(e.largest_rise, round_off) << h;
    EXPECT_LT(e.drift_last, -round_off) << h;
    // Small: the loss is the energy of the modes beyond the step's resolution (h omega >> 1),
    // which the sudden gravity barely excites. A method that damped the resolved first mode
    // (h omega_1 = 0.09) by even 1 % per period would lose ~3 % of the kinetic energy here.
    constexpr double kSmallLoss = 1e-3;
    EXPECT_GT(e.drift_last, -kSmallLoss * e.kinetic_max) << h;
    losses.push_back(-e.drift_last);
  }
  // and it shrinks as the step resolves more modes: measured 27 times smaller at a quarter of
  // the step; at least 4.
  constexpr double kMinimumLossRatio = 4.0;
  EXPECT_GT(losses[0], kMinimumLossRatio * losses[1]);
}

// ---------------------------------------------------------------------------------------------
// The right-angle cantilever (REFERENCE.md section 6)

std::string right_angle_text(const std::string& analysis) {
  std::string text = read_text(dynamic_model_path("right_angle_cantilever.yaml"));
  const std::string from = "analysis: {type: dynamic, t_end: 30.0, rtol: 1.0e-6, atol: 1.0e-8}";
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the analysis line of right_angle_cantilever.yaml changed";
  if (at != std::string::npos) text.replace(at, from.size(), "analysis: {" + analysis + "}");
  return text;
}

// The published peaks, their tolerances (the digitising uncertainty) and the peak search are
// those of dynamics_right_angle_test.cpp: check_right_angle_first_peaks, dynamics_models.hpp.

void check_right_angle_peaks(const std::string& analysis) {
  const DynamicRun run = integrate_yaml(right_angle_text(analysis), "right_angle_cantilever.yaml");
  ASSERT_TRUE(run.report.ok) << run.report.message;
  std::printf("[measured] right-angle cantilever, %s: %s, %.2f s\n", analysis.c_str(),
              run.report.message.c_str(), run.seconds);
  check_right_angle_first_peaks(run);
}

// Adaptive at rtol 1e-4, atol 1e-6: 210 steps (0 rejected), 0.24 s with flexdyn's stepping
// (ARKStep's took 1013 steps, ~1 s), the peaks within their tolerances of Simo & Vu-Quoc's.
// Measured alternatives with ARKStep: the model's own tolerances (rtol 1e-6, atol 1e-8) took
// 5146 steps, ~2.1 s; fixed step 0.02 with them 1500 steps (docs/verification.md); step 0.05
// (600 steps) runs too.
TEST(DynamicsImplicit, RightAngleCantileverMatchesSimoVuQuoc) {
  check_right_angle_peaks(
      "type: dynamic, t_end: 30.0, integrator: esdirk, rtol: 1.0e-4, atol: 1.0e-6");
}

// The step integrator: auto chooses here (2 pi / omega_1 / 70 = 0.0995): the elbow turns through
// about 0.1 rad per step at the peaks, and the stages' Newton diverged with the Jacobian of the
// step's start (t = 5.67) until flexdyn's stepping took a Jacobian at a stage that fails (docs/
// dynamics.md, "Newton"); measured 302 steps, about 6.7 Newton iterations per stage, 618
// Jacobians, the tip history within 7e-6 of ARKStep's at the same step.
TEST(DynamicsImplicit, RightAngleCantileverAtAutosLargeFixedStepMatchesSimoVuQuoc) {
  check_right_angle_peaks("type: dynamic, t_end: 30.0, integrator: esdirk, step: 0.0995");
}

// ---------------------------------------------------------------------------------------------
// State order

/// One run of the model `yaml` with the node blocks in `order` (solve_dynamic as integrate() calls
/// it, the system built here with the order given instead of state_order(settings)).
DynamicRun integrate_in_order(const std::string& yaml, system::StateOrder order) {
  DynamicRun run;
  run.model = testing::read_model(yaml, "ordered.yaml");
  if (!run.model) return run;
  run.structure = std::make_unique<system::Structure>(*run.model);
  run.settings = solvers::dynamic_settings(*run.model);
  run.system = std::make_unique<system::DynamicSystem>(
      *run.structure, run.model->rotation_parameters, run.model->inertia, order);
  system::DynamicWorkspace workspace = run.system->make_workspace();
  const auto observer = [&](double t, const system::Vector& y) {
    run.frames.push_back(run.system->make_frame(t, y.data(), workspace));
  };
  const auto start = std::chrono::steady_clock::now();
  run.report = solvers::solve_dynamic(*run.system, run.settings, observer, nullptr);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

// The model order of right_angle_cantilever.yaml is root, elbow, tip, then the interior nodes
// leg1/1 .. leg1/9, leg2/1 .. leg2/9 (docs/model_reader.md, "Order in the model"): the element
// leg2:10 joins tip (index 2) and leg2/9 (index 20), a half-bandwidth of (18 + 1) 12 - 1 = 227
// entries, and 2 * 227 + 1 >= 253 / 2 sends the run to the dense Jacobian. Reverse Cuthill-McKee
// makes the chain's node blocks consecutive: (1 + 1) 12 - 1 = 23, a band Jacobian. Fixed steps
// through the pulse (to t = 2), so that both runs take the same steps.
TEST(DynamicsImplicit, BandwidthOrderGivesTheResultsOfTheModelOrder) {
  const std::string yaml =
      right_angle_text("type: dynamic, t_end: 2.0, integrator: esdirk, step: 0.01");
  const DynamicRun band = integrate_in_order(yaml, system::StateOrder::kBandwidth);
  const DynamicRun nodes = integrate_in_order(yaml, system::StateOrder::kNodes);
  ASSERT_TRUE(band.report.ok) << band.report.message;
  ASSERT_TRUE(nodes.report.ok) << nodes.report.message;
  const int block = band.system->node_block();
  const int n = band.system->state_size();
  const int m_band = band.system->jacobian_half_bandwidth();
  const int m_nodes = nodes.system->jacobian_half_bandwidth();
  EXPECT_EQ(m_band, 2 * block - 1);
  EXPECT_EQ(m_nodes, 19 * block - 1);
  // the explicit integrator keeps the model's order, the implicit one asks for the band order
  solvers::DynamicSettings settings;
  EXPECT_EQ(solvers::state_order(settings), system::StateOrder::kNodes);
  settings.integrator = TimeIntegrator::kEsdirk;
  EXPECT_EQ(solvers::state_order(settings), system::StateOrder::kBandwidth);

  double diff = 0.0, scale = 0.0;
  ASSERT_EQ(band.size(), nodes.size());
  for (std::size_t k = 0; k < band.size(); ++k)
    for (std::size_t i = 0; i < band.frames[k].nodes.size(); ++i) {
      const model::NodeResult& a = band.at(k, static_cast<int>(i));
      const model::NodeResult& b = nodes.at(k, static_cast<int>(i));
      diff = std::max({diff, (a.displacement - b.displacement).norm(),
                       (a.velocity - b.velocity).norm(), (a.q - b.q).norm()});
      scale = std::max({scale, b.displacement.norm(), b.velocity.norm()});
    }
  std::printf(
      "[measured] right-angle cantilever to t = 2, esdirk step 0.01: half-bandwidth %d "
      "(band order: %s, %.2f s) vs %d (model order, dense: %s, %.2f s); state size %d; "
      "largest difference of u, v, q %.3e of the largest |u|, |v| %.3g\n",
      m_band, band.report.message.c_str(), band.seconds, m_nodes, nodes.report.message.c_str(),
      nodes.seconds, n, diff / scale, scale);
  // The same steps; the two orders' Jacobians and factorisations differ in their last digits, so
  // Newton's iterates do too, but both converge to the same stage values: measured 6.6e-12
  // to 8.4e-12 of the motion's size. 1e-9 leaves room for round-off and stays far below Newton's
  // stopping tolerance (0.1 rtol = 1e-7), which a wrong band would reach. An iterate that ends just
  // at the stopping test may need one iteration more in one order (measured: 2537 and 2535 of about
  // 2500, with the maximum-order predictor), so the counts agree to 1 %.
  constexpr double kSameResults = 1e-9;
  constexpr double kSameIterations = 0.01;
  EXPECT_LT(diff, kSameResults * scale);
  EXPECT_EQ(band.report.steps, nodes.report.steps);
  EXPECT_NEAR(band.report.newton_iterations, nodes.report.newton_iterations,
              kSameIterations * nodes.report.newton_iterations);
  // one right-hand side per Newton iteration; the exact sparse Jacobian (KLU) spends none, in
  // either order (the band and dense difference quotients, 2 m + 1 and n right-hand sides per
  // Jacobian, remain for `inertia: paper` and joints)
  EXPECT_EQ(band.report.jacobian_evaluations, nodes.report.jacobian_evaluations);
  EXPECT_EQ(nodes.report.rhs_evaluations - band.report.rhs_evaluations,
            nodes.report.newton_iterations - band.report.newton_iterations);
}

// ---------------------------------------------------------------------------------------------
// Failure

// The rigid body spinning at 20 rad/s about its intermediate axis with step 2 (40 rad per
// step, 2.5 rad in its smallest substep, 1/16): Newton diverges in the first step and the run
// exits 1 with the advice; step 0.02 integrates it.
TEST(DynamicsImplicit, StepTooLargeForNewtonExitsOneWithTheAdvice) {
  const auto dir = fresh_directory("implicit_failure");
  const auto model = dir / "tumbling_body.yaml";
  {
    std::ofstream out(model);
    out << "title: tumbling body, step far too large for Newton\n"
        << "analysis: {type: dynamic, t_end: 2.0, integrator: esdirk, step: 2.0}\n"
        << "nodes:\n"
        << "  - {id: body, position: [0, 0, 0], mass: 1, inertia: [1, 2, 3], "
           "angular_velocity: [1.0, 20.0, 1.0]}\n"
        << "output: {every: 0.5, vtk: false}\n";
  }
  const ProgramRun run = run_program(model, "implicit_failure_run");
  std::printf("[measured] tumbling body, esdirk step 2: exit %d, stderr: %s", run.exit_code,
              run.stderr_text.c_str());
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1) << run.stderr_text;
  // the step's start, not the stage time where ARKODE gave up: the first step starts at 0
  EXPECT_NE(run.stderr_text.find("the Newton iteration of the implicit integrator did not "
                                 "converge in the step from t = 0, "),
            std::string::npos)
      << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(", even in substeps of 1/16 of `step`: reduce `step`"),
            std::string::npos)
      << run.stderr_text;
  const std::string summary = read_text(run.out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"newton_iterations\": "), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"jacobian_evaluations\": "), std::string::npos) << summary;
  // the initial state is on disk, nothing after it
  const Table energy = read_table(run.out / "energy.csv");
  ASSERT_EQ(energy.rows.size(), 1u);
  EXPECT_EQ(energy.values("time")[0], 0.0);
  // the step, not the model, was the trouble
  std::string text = read_text(model);
  const std::string from = "step: 2.0";
  text.replace(text.find(from), from.size(), "step: 0.02");
  const DynamicRun fine = integrate_yaml(text, "tumbling_body.yaml");
  EXPECT_TRUE(fine.report.ok) << fine.report.message;
  EXPECT_EQ(fine.report.steps, 100);
}

// The same body at step 0.5 (10 rad per step): Newton fails on each whole step, even with the
// failing stage's Jacobian, so each is done in substeps (down to 1/16, 0.63 rad) and the run
// ends on the step's grid with the angular velocity of a fine run.
TEST(DynamicsImplicit, StepTooLargeForNewtonIsDoneInSubsteps) {
  const std::string text =
      "title: tumbling body, step too large for Newton\n"
      "analysis: {type: dynamic, t_end: 2.0, integrator: esdirk, step: 0.5}\n"
      "nodes:\n"
      "  - {id: body, position: [0, 0, 0], mass: 1, inertia: [1, 2, 3], "
      "angular_velocity: [1.0, 20.0, 1.0]}\n"
      "output: {every: 0.5, vtk: false}\n";
  const DynamicRun split = integrate_yaml(text, "tumbling_split.yaml");
  ASSERT_TRUE(split.report.ok) << split.report.message;
  std::printf("[measured] tumbling body, esdirk step 0.5: %s\n", split.report.message.c_str());
  EXPECT_EQ(split.report.split_steps, 4);  // every one of the 4 steps
  EXPECT_GT(split.report.steps, 4);
  EXPECT_NE(split.report.message.find("4 steps split"), std::string::npos);
  ASSERT_EQ(split.size(), 5u);
  EXPECT_EQ(split.time(4), 2.0);
  std::string fine_text = text;
  fine_text.replace(fine_text.find("step: 0.5"), 9, "step: 0.001");
  const DynamicRun fine = integrate_yaml(fine_text, "tumbling_fine.yaml");
  ASSERT_TRUE(fine.report.ok) << fine.report.message;
  EXPECT_EQ(fine.report.split_steps, 0);
  const Eigen::Vector3d w = split.at(4, 0).angular_velocity;
  const Eigen::Vector3d w_fine = fine.at(4, 0).angular_velocity;
  const double relative = (w - w_fine).norm() / w_fine.norm();
  std::printf("[measured] angular velocity at t = 2 against step 0.001: %.1e of |w|\n", relative);
  // ESDIRK4 at 1/16 of the step (0.031, 0.63 rad per substep) on 40 rad of tumbling: measured
  // 5e-4; a substep taken twice or skipped, or a grid point missed, is off by percents
  EXPECT_LT(relative, 2e-3);
}

/// examples/deployable_boom.yaml run to t_end with esdirk at `step` (its analysis lines
/// replaced; empty when the example no longer has them, which fails the test's run).
std::string boom_with(const std::string& t_end, const std::string& step) {
  std::string text =
      read_text(std::filesystem::path(FLEXDYN_SOURCE_DIR) / "examples" / "deployable_boom.yaml");
  const std::string from = "  t_end: 15\n  integrator: esdirk\n  step: 0.005\n";
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "deployable_boom.yaml's analysis lines changed";
  if (at == std::string::npos) return {};
  return text.replace(at, from.size(),
                      "  t_end: " + t_end + "\n  integrator: esdirk\n  step: " + step + "\n");
}

// The boom of examples/deployable_boom.yaml (joints: the exact Jacobian with KLU) at step
// 0.05, ten times the example's: Newton fails on the first whole steps (the segments' axial
// modes turn with the hinges, h omega ~ 2500), which are done in substeps with joints too,
// and the tip ends where a run at step 0.0025 puts it.
TEST(DynamicsImplicit, JointedStepTooLargeForNewtonIsDoneInSubsteps) {
  const DynamicRun split = integrate_yaml(boom_with("0.3", "0.05"), "boom_split.yaml");
  ASSERT_TRUE(split.report.ok) << split.report.message;
  std::printf("[measured] boom, esdirk step 0.05: %s\n", split.report.message.c_str());
  EXPECT_GT(split.report.split_steps, 0);
  EXPECT_NE(split.report.message.find("steps split where Newton failed"), std::string::npos);
  ASSERT_EQ(split.size(), 7u);  // outputs every 0.05 to 0.3: each on the grid
  EXPECT_NEAR(split.time(6), 0.3, 1e-12);
  const DynamicRun fine = integrate_yaml(boom_with("0.3", "0.0025"), "boom_fine.yaml");
  ASSERT_TRUE(fine.report.ok) << fine.report.message;
  EXPECT_EQ(fine.report.split_steps, 0);
  const int tip = split.node("tip");
  const double moved = (fine.position(6, tip) - fine.position(0, tip)).norm();
  const double off = (split.position(6, tip) - fine.position(6, tip)).norm();
  std::printf("[measured] tip at t = 0.3 against step 0.0025: %.1e of its %.3f m travel\n",
              off / moved, moved);
  // measured 3.4e-6 (2e-6 at t = 1); a substep taken twice or skipped is off by the travel of a
  // substep, 1e-2 of it and more
  EXPECT_LT(off, 1e-4 * moved);
}

// The boom as in the example (15 s at step 0.005): a step that leaves the joints is projected
// back onto them, and the integrator goes on from the projected state with its Jacobian and its
// last step (a restart would take a new Jacobian at every projected step).
TEST(DynamicsImplicit, JointedStepsKeepTheirJacobianAcrossTheProjections) {
  const DynamicRun run = integrate_yaml(boom_with("15", "0.005"), "boom_projected.yaml");
  ASSERT_TRUE(run.report.ok) << run.report.message;
  std::printf("[measured] boom, esdirk step 0.005: %s, %ld projections\n",
              run.report.message.c_str(), run.report.projections);
  EXPECT_EQ(run.report.steps, 3000);
  // measured 891 projected steps (a step is projected when it leaves the joints by more than
  // the projection's tolerance) and 294 Jacobians; a restart would take one per projected step
  EXPECT_GT(run.report.projections, 500);
  EXPECT_LT(run.report.jacobian_evaluations, run.report.projections / 2);
  // measured 2.5 Newton iterations per stage (five implicit stages a step); ARKStep took 3.1
  EXPECT_LT(run.report.newton_iterations, 4 * 5 * run.report.steps);
}

// The same boom at step 0.5: Newton fails on the first step even in its substeps of 1/16
// (0.031), and the run ends there with the advice, its grid step counted once as split.
TEST(DynamicsImplicit, JointedStepFarTooLargeFailsAfterItsSmallestSubsteps) {
  const DynamicRun run = integrate_yaml(boom_with("1", "0.5"), "boom_far_too_large.yaml");
  std::printf("[measured] boom, esdirk step 0.5: %s\n", run.report.message.c_str());
  EXPECT_FALSE(run.report.ok);
  EXPECT_NE(run.report.message.find("did not converge in the step from t = 0, even in substeps "
                                    "of 1/16 of `step`: reduce `step`"),
            std::string::npos)
      << run.report.message;
  EXPECT_EQ(run.report.split_steps, 1);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
