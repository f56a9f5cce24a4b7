// The two beam inertia models (MODEL_FORMAT.md `formulation: inertia`): `conserving` holds each
// node's lumped rotary inertia fixed in its node axes; `paper` holds each element's share fixed
// in the current beam-chord frame E = H E0 (paper eqs 63-69), so it changes in the node axes as
// the beam bends, while the equations keep the form I w' + w x I w = M (eq 72, without a dI/dt
// term): kinetic energy 1/2 w . I w is then not conserved, dK/dt = w . M + 1/2 w . I' w.
// Free spinning beams, no supports, no gravity (REFERENCE.md 5: energy constant):
// - a flexible beam spinning and bending: conserving keeps kinetic + strain constant, with a
//   drift that falls with rtol (an integration error); paper drifts by an amount that does not
//   fall with rtol (a model property): the drift size is recorded;
// - a stiff beam spinning almost rigidly (chord and node axes turn together, I' ~ 0): both
//   models give the same motion to 1e-3 of the beam length.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

constexpr double kSpin = 2.0;  // rad/s about z
constexpr int kElements = 4;

/// A beam from (-1, 0, 0) to (1, 0, 0) spinning about z (node velocities W z x x, node angular
/// velocities W z), with an out-of-plane bending velocity v_z = bend (1 - 3 x^2) / 2 (zero
/// net momentum over the lumped masses is not needed: the beam flies freely).
std::string spinning_yaml(const std::string& inertia, double stiffness, double bend, double t_end,
                          double rtol) {
  std::ostringstream y;
  y << "title: free spinning beam, inertia " << inertia << "\n"
    << "analysis: {type: dynamic, t_end: " << num(t_end) << ", rtol: " << num(rtol)
    << ", atol: " << num(1e-3 * rtol) << "}\n"
    << "formulation: {inertia: " << inertia << "}\n"
    << "sections:\n"
    << "  - {id: s, EA: " << num(1e3 * stiffness) << ", GA2: " << num(1e3 * stiffness)
    << ", GA3: " << num(1e3 * stiffness) << ", GJ: " << num(stiffness)
    << ", EI2: " << num(stiffness) << ", EI3: " << num(stiffness)
    << ", rhoA: 1.0, rhoJ: 0.01, rhoI2: 0.005, rhoI3: 0.005}\n"
    << "nodes:\n";
  for (int k = 0; k <= kElements; ++k) {
    const double x = -1.0 + 2.0 * k / kElements;
    const Vec3 v =
        kSpin * Vec3::UnitZ().cross(Vec3(x, 0, 0)) + Vec3(0, 0, bend * (1.0 - 3.0 * x * x) / 2.0);
    y << "  - {id: n" << k << ", position: " << vec(Vec3(x, 0, 0)) << ", velocity: " << vec(v)
      << ", angular_velocity: " << vec(kSpin * Vec3::UnitZ()) << "}\n";
  }
  y << "beams:\n";
  for (int k = 0; k < kElements; ++k)
    y << "  - {id: b" << k << ", nodes: [n" << k << ", n" << k + 1 << "], section: s}\n";
  y << "output: {every: 0.01, elements: none, vtk: false}\n";
  return y.str();
}

struct Drift {
  double energy = 0.0;  // max |K + U - (K + U)(0)| / (K + U)(0)
  long steps = 0;
};

Drift energy_drift(const std::string& inertia, double rtol) {
  const DynamicRun run =
      integrate_yaml(spinning_yaml(inertia, 1.0, 0.5, 5.0, rtol), "spinning.yaml");
  EXPECT_TRUE(run.report.ok) << run.report.message;
  Drift d;
  d.steps = run.report.steps;
  const double e0 = run.energy(0).kinetic + run.energy(0).strain;
  for (std::size_t k = 0; k < run.size(); ++k)
    d.energy = std::max(d.energy, std::abs(run.energy(k).kinetic + run.energy(k).strain - e0) / e0);
  return d;
}

TEST(DynamicsInertiaModel, ConservingKeepsEnergyPaperDoesNot) {
  constexpr double kRtol = 1e-8;
  const Drift c = energy_drift("conserving", kRtol);
  const Drift c10 = energy_drift("conserving", kRtol / 10);
  const Drift p = energy_drift("paper", kRtol);
  const Drift p10 = energy_drift("paper", kRtol / 10);
  std::printf(
      "[measured] flexible spinning beam, relative energy drift over t = 0..5: "
      "conserving %.2e (rtol %g), %.2e (rtol %g); paper %.2e, %.2e\n",
      c.energy, kRtol, c10.energy, kRtol / 10, p.energy, p10.energy);
  // conserving: within the a priori bound of error-per-step control (steps x rtol), and an
  // integration error (falls with rtol; ~10 per decade, 3 allows pre-asymptotic scatter)
  constexpr double kMinimumDecrease = 3.0;
  EXPECT_LT(c.energy, static_cast<double>(c.steps) * kRtol);
  EXPECT_LT(c10.energy * kMinimumDecrease, c.energy);
  // paper: beyond that bound, and the same at both tolerances (a property of the model; 10 %
  // for the integration error in it)
  constexpr double kSameDrift = 0.1;
  EXPECT_GT(p.energy, static_cast<double>(p.steps) * kRtol);
  EXPECT_NEAR(p10.energy, p.energy, kSameDrift * p.energy);
}

TEST(DynamicsInertiaModel, BothModelsAgreeForAlmostRigidSpin) {
  // stiff beam (EI = 100: first free-free bending frequency 22.37 sqrt(EI / (rhoA L^4)) = 56
  // rad/s, 28 times the spin), small bending velocity: the chord turns with the node axes up to
  // the small bending rotations, so the two inertia models differ only by terms of that order
  constexpr double kStiff = 100.0, kBend = 0.01, kTEnd = 2.0, kRtol = 1e-8;
  const DynamicRun c =
      integrate_yaml(spinning_yaml("conserving", kStiff, kBend, kTEnd, kRtol), "c.yaml");
  const DynamicRun p =
      integrate_yaml(spinning_yaml("paper", kStiff, kBend, kTEnd, kRtol), "p.yaml");
  ASSERT_TRUE(c.report.ok && p.report.ok);
  ASSERT_EQ(c.size(), p.size());
  double dx = 0.0, dr = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k)
    for (int n = 0; n <= kElements; ++n) {
      dx = std::max(dx, (c.position(k, n) - p.position(k, n)).norm());
      dr = std::max(dr, rotation_distance(c.rotation(k, n), p.rotation(k, n)));
    }
  constexpr double kLength = 2.0;
  std::printf(
      "[measured] almost rigid spin, conserving vs paper inertia over t = 0..%g: "
      "position %.2e of L, rotation %.2e rad; %.2f + %.2f s\n",
      kTEnd, dx / kLength, dr, c.seconds, p.seconds);
  constexpr double kAgreement = 1e-3;
  EXPECT_LT(dx / kLength, kAgreement);
  EXPECT_LT(dr, kAgreement);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
