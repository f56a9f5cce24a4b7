// Energy balance under gravity (analytic, grade A): a flexible beam pinned at one end (support
// `fix: translations`, rotations free) released from rest in a horizontal position swings down
// under gravity and bends. With the conserving inertia model the semi-discrete equations
// conserve kinetic + strain - W, W the work of gravity integrated with the state; checks:
// - total = kinetic + strain - W stays at its initial value 0 (MODEL_FORMAT.md energy.csv);
// - the integrated W equals the closed form sum_n m_n g . (x_n(t) - x_n(0)) (lumped masses),
//   an independent check of the work integration: W' = sum m_n g . v_n and u_n' = v_n make
//   W - sum m_n g . u_n a linear invariant, which every Runge-Kutta method keeps exactly, so
//   the two agree to round-off;
// - the energy error is an integration error: it falls when rtol falls.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"
#include "dynamics_models.hpp"

namespace flexdyn::dynamics_verification {
namespace {

const Vec3 kGravity(0, 0, -9.81);

std::string pendulum_yaml(double rtol) {
  return flexible_pendulum_yaml(vec(kGravity),
                                "rtol: " + num(rtol) + ", atol: " + num(1e-3 * rtol));
}

struct Balance {
  double total_drift = 0.0;  // max |total - total(0)| / max kinetic
  double work_error = 0.0;   // max |W - W_closed_form| / max kinetic
  double kinetic_max = 0.0, strain_max = 0.0;
  long steps = 0;
  double seconds = 0.0;
};

Balance balance(double rtol) {
  const DynamicRun run = integrate_yaml(pendulum_yaml(rtol), "pendulum.yaml");
  EXPECT_TRUE(run.report.ok) << run.report.message;
  Balance b;
  b.steps = run.report.steps;
  b.seconds = run.seconds;
  const std::vector<double> mass = lumped_masses(*run.model);
  const double total0 = run.energy(0).total();
  for (std::size_t k = 0; k < run.size(); ++k)
    b.kinetic_max = std::max(b.kinetic_max, run.energy(k).kinetic);
  for (std::size_t k = 0; k < run.size(); ++k) {
    const model::Energy& e = run.energy(k);
    double w_closed = 0.0;
    for (std::size_t n = 0; n < mass.size(); ++n)
      w_closed += mass[n] * kGravity.dot(run.frames[k].nodes[n].displacement);
    b.total_drift = std::max(b.total_drift, std::abs(e.total() - total0) / b.kinetic_max);
    b.work_error = std::max(b.work_error, std::abs(e.external_work - w_closed) / b.kinetic_max);
    b.strain_max = std::max(b.strain_max, e.strain);
  }
  return b;
}

TEST(DynamicsGravityEnergy, PendulumKeepsKineticPlusStrainMinusWork) {
  constexpr double kRtol = 1e-8;
  const Balance a = balance(kRtol);
  const Balance b = balance(kRtol / 10);
  std::printf(
      "[measured] pendulum under gravity, rtol %g: %ld steps, max kinetic %.4g, max "
      "strain %.3g, total drift %.2e, W vs closed form %.2e; rtol %g: %.2e, %.2e; %.2f "
      "s\n",
      kRtol, a.steps, a.kinetic_max, a.strain_max, a.total_drift, a.work_error, kRtol / 10,
      b.total_drift, b.work_error, a.seconds + b.seconds);
  // the beam really bends: strain energy is a visible share of the motion
  EXPECT_GT(a.strain_max, 1e-4 * a.kinetic_max);
  // a priori bound of error-per-step control: the sum of the local errors, steps x rtol
  const double kBound = static_cast<double>(a.steps) * kRtol;
  EXPECT_LT(a.total_drift, kBound);
  // integration errors fall with rtol (~10 per decade; 3 allows pre-asymptotic scatter)
  constexpr double kMinimumDecrease = 3.0;
  EXPECT_LT(b.total_drift * kMinimumDecrease, a.total_drift);
  // the linear invariant: round-off of sums of ~1e4 terms of size ~kinetic (1e4 eps ~ 2e-12)
  constexpr double kRoundOff = 1e-11;
  EXPECT_LT(a.work_error, kRoundOff);
  EXPECT_LT(b.work_error, kRoundOff);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
