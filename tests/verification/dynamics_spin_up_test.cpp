// Spin-up of a cantilever on a driven hub, through the program and its result files
// (models_dynamic/spin_up.yaml): the Kane, Ryan & Banerjee (1987) beam (L = 10, rhoA = 1.2,
// EI = 1.4e4, EA = 2.8e7; first bending frequency 3.80 rad/s), the hub node turned about z by
// the smooth spin-up profile to w_s = 6 rad/s in T = 15 s, its translations held by a support
// (`fix: translations` beside the prescribed rotation on the same node).
//
// Checks (analytic arguments, grade A):
// - the hub node follows the prescribed rotation: nodes.csv q = rotation by angle(t) about z,
//   to round-off (1e-12);
// - geometric stiffening keeps the tip deflection bounded. In the frame turning with the hub
//   the first in-plane mode has the squared frequency w1^2 + (1.193 - 1) W^2 at spin speed W
//   (centrifugal stiffening 1.193 W^2, Southwell's coefficient of a cantilever on the axis,
//   minus the centrifugal softening W^2); a linear model without the stiffening has
//   w1^2 - W^2, negative once W > w1 (t > 10.5 s here), and its deflection grows like
//   exp(sqrt(W^2 - w1^2) t), a factor ~1e4 over 2 s at W = 6. Asserted bounds:
//   (a) |deflection| <= 11 q0 L^4 / (120 EI) = 0.629 at all times, the quasi-static tip
//       deflection of the non-rotating cantilever under the peak spin-up load q(x) = rhoA a x,
//       a = 2 w_s / T = 0.8 rad/s^2: the spin-up is slow (T = 15 s, 9 bending periods), so the
//       response is quasi-static, and the net stiffening only lowers it;
//   (b) after the spin-up (constant speed) the vibration does not grow: the largest deflection
//       in the last second is within twice that of the first second after T;
// - energy.csv: total = kinetic + strain - external_work constant (the drive's work).
// The model's integrator (verner) and `integrator: auto` (esdirk with adaptive steps, through the
// re-basings of the Rodrigues parameters) are both held to these checks, the implicit run's
// energy balance to auto's accuracy target (1e-3) rather than to rtol.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

constexpr double kSpinSpeed = 6.0, kSpinTime = 15.0;  // spin_up.yaml
constexpr double kLength = 10.0, kRhoA = 1.2, kEI = 1.4e4;

/// The prescribed hub angle (Kane et al. 1987 spin-up profile), as in spin_up.yaml.
double hub_angle(double t) {
  if (t < kSpinTime)
    return kSpinSpeed / kSpinTime *
           (t * t / 2 +
            std::pow(kSpinTime / (2 * M_PI), 2) * (std::cos(2 * M_PI * t / kSpinTime) - 1));
  return kSpinSpeed * (t - kSpinTime / 2);
}

struct SpinUpMeasures {
  double hub_error = 0.0;                // rad, largest over the output times
  double max_deflection = 0.0;           // tip, across the beam in the hub's frame
  double first_after = 0.0, last = 0.0;  // largest deflection in the first, last second after T
  double total_drift = 0.0;              // energy.csv total, relative to the final kinetic energy
};

SpinUpMeasures measure(const ProgramRun& run, const char* label) {
  SpinUpMeasures m;
  const Table nodes = read_table(run.out / "nodes.csv");
  const Table energy = read_table(run.out / "energy.csv");
  const auto t = nodes.values("time", "hub");
  const auto q0 = nodes.values("q0", "hub"), q1 = nodes.values("q1", "hub"),
             q2 = nodes.values("q2", "hub"), q3 = nodes.values("q3", "hub");
  const auto x = nodes.values("x", "tip"), y = nodes.values("y", "tip");
  EXPECT_EQ(t.size(), x.size());
  EXPECT_GT(t.size(), 100u);
  const double t_end = t.empty() ? 0.0 : t.back();
  for (std::size_t k = 0; k < t.size() && k < x.size(); ++k) {
    const double angle = hub_angle(t[k]);
    const Mat3 expected = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
    m.hub_error = std::max(
        m.hub_error, rotation_distance(rotation_of_q({q0[k], q1[k], q2[k], q3[k]}), expected));
    // tip deflection across the beam in the frame turning with the hub (beam along x at t = 0)
    const double deflection = -std::sin(angle) * x[k] + std::cos(angle) * y[k];
    m.max_deflection = std::max(m.max_deflection, std::abs(deflection));
    if (t[k] > kSpinTime && t[k] <= kSpinTime + 1.0)
      m.first_after = std::max(m.first_after, std::abs(deflection));
    if (t[k] > t_end - 1.0) m.last = std::max(m.last, std::abs(deflection));
  }
  const auto total = energy.values("total");
  const auto kinetic = energy.values("kinetic");
  for (double v : total) m.total_drift = std::max(m.total_drift, std::abs(v - total.front()));
  m.total_drift /= kinetic.back();
  std::printf(
      "[measured] spin-up, %s: hub rotation error %.2e rad; max tip deflection %.4f; after "
      "spin-up: first second %.4f, last second %.4f; energy total drift %.2e of the final "
      "kinetic energy %.1f; %.2f s\n",
      label, m.hub_error, m.max_deflection, m.first_after, m.last, m.total_drift, kinetic.back(),
      run.seconds);
  return m;
}

/// The analytic checks of the file's header, whatever the integrator.
void expect_hub_and_bounded_tip(const SpinUpMeasures& m) {
  const double alpha_max = 2.0 * kSpinSpeed / kSpinTime;
  const double q_tip = kRhoA * alpha_max * kLength;
  const double kQuasiStaticBound = 11.0 * q_tip * std::pow(kLength, 4) / (120.0 * kEI);
  // The hub orientation is set from the time function itself; only round-off separates them
  // (the angle reaches 57 rad: eps * 57 ~ 1e-14).
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(m.hub_error, kRoundOff);
  EXPECT_LT(m.max_deflection, kQuasiStaticBound);
  constexpr double kNoGrowth = 2.0;
  EXPECT_LT(m.last, kNoGrowth * m.first_after);
}

TEST(DynamicsSpinUp, HubFollowsTheProfileAndStiffeningBoundsTheTip) {
  const ProgramRun run = run_program(dynamic_model_path("spin_up.yaml"), "spin_up");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const SpinUpMeasures m = measure(run, "verner");
  expect_hub_and_bounded_tip(m);
  // Work and energies: the drive's power integrated with the state at rtol 1e-6. With a
  // 6th-order integration the global error follows the tolerance (error ~ rtol), so the energy
  // error of the run, relative to the energy put in, stays below rtol (measured 2.5e-10; a
  // 3rd-order integration created 9 % of it).
  constexpr double kRtol = 1e-6;  // spin_up.yaml
  EXPECT_LT(m.total_drift, kRtol);
}

// `integrator: auto` picks esdirk from the stiff axial modes (adaptive steps); the beam's
// Rodrigues parameters are re-based a few times a turn. Before the re-basing's restart dropped
// the last step's derivative from Newton's first guess, and before steps that Newton cannot
// do whole were split, this run failed (near t = 5.6) and auto fell back to verner.
TEST(DynamicsSpinUp, AutoRunsTheImplicitIntegratorThroughTheRebasings) {
  const auto dir = fresh_directory("spin_up_auto");
  std::string text = read_text(dynamic_model_path("spin_up.yaml"));
  const std::string from = "analysis: {type: dynamic,";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "analysis: {type: dynamic, integrator: auto,");
  const auto model = dir / "spin_up_auto.yaml";
  std::ofstream(model) << text;
  const ProgramRun run = run_program(model, "spin_up_auto_run");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const std::string summary = read_text(run.out / "summary.json");
  EXPECT_NE(summary.find("\"integrator\": \"esdirk\""), std::string::npos) << summary;
  EXPECT_EQ(summary.find("verner instead"), std::string::npos) << summary;
  const SpinUpMeasures m = measure(run, "auto (esdirk)");
  expect_hub_and_bounded_tip(m);
  // L-stable steps damp the unresolved axial modes (docs/dynamics.md): the energy balance
  // holds to the time error of the steps, not to rtol; auto promises results within 1e-3 of a
  // converged run (docs/dynamics.md, "integrator: auto"), so the balance must hold to that
  // (measured 6.7e-4 with adaptive steps, 7.5e-4 with the fixed step auto took before; verner's
  // 1.4e-10)
  EXPECT_LT(m.total_drift, 1e-3);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
