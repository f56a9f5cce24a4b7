// Double pendulum of two rigid bodies on revolute joints (analytic equations, grade A), through
// the program and its result files. Link 1 (mass m1, inertia J1 about its centre, centre at a1
// from the ground pivot O) carries at l1 from O the hinge of link 2 (m2, J2, centre at a2 from
// that hinge); both hinge axes along y, gravity along -z, both links released at rest
// horizontal along +x: the energetic start whose motion is chaotic (the second link turns over).
//
// With alpha_i the angle of link i turned about +y from +x (the joint coordinates are
// q_1 = alpha_1, q_2 = alpha_2 - alpha_1, MODEL_FORMAT.md) and e(alpha) = (cos, 0, -sin), the
// centres are c1 = a1 e(alpha1), c2 = l1 e(alpha1) + a2 e(alpha2); the kinetic energy
// T = (m1 a1^2 + J1) alpha1'^2 / 2 + m2 |c2'|^2 / 2 + J2 alpha2'^2 / 2 and the potential
// V = m1 g c1_z + m2 g c2_z give by Lagrange's equations d/dt dT/dq' - dT/dq + dV/dq = 0
//   M11 alpha1'' + M12 alpha2'' = -m2 l1 a2 sin(alpha1 - alpha2) alpha2'^2
//                                 + (m1 a1 + m2 l1) g cos alpha1
//   M12 alpha1'' + M22 alpha2'' =  m2 l1 a2 sin(alpha1 - alpha2) alpha1'^2 + m2 a2 g cos alpha2
// M11 = m1 a1^2 + J1 + m2 l1^2, M22 = m2 a2^2 + J2, M12 = m2 l1 a2 cos(alpha1 - alpha2): the
// compound double pendulum of the textbooks (the point-mass one for J = 0, a1 = l1).
// Checks:
// - the two angles and the two centres against this system integrated here by the classical
//   Runge-Kutta method at a fixed small step, for t <= 1 (before chaos amplifies the
//   integration errors of either solution beyond comparison);
// - over the whole chaotic run the energy total of energy.csv (kinetic - work of gravity; ideal
//   joints do no work) stays at its initial 0, and the joints hold to round-off
//   (summary.json constraint_position, constraint_velocity).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

// two uniform rods of length 1 and mass 1 (J = m L^2 / 12 about the hinge axis through the
// centre): a chaotic motion from horizontal (a perturbation of 1e-9 of an angle grows to 3e-5 by
// t = 10 s, and the second link turns over several times)
constexpr double kM1 = 1.0, kA1 = 0.5, kL1 = 1.0, kJ1 = 1.0 / 12;
constexpr double kM2 = 1.0, kA2 = 0.5, kJ2 = 1.0 / 12;
constexpr double kG = 9.81;
constexpr double kTEnd = 10.0, kEvery = 0.01, kCompareUntil = 1.0;
constexpr double kRtol = 1e-12, kCoarseRtol = 1e-10;

std::string double_pendulum_yaml(double rtol) {
  std::ostringstream y;
  y << "title: double pendulum of two rigid links released horizontal\n"
    << "analysis: {type: dynamic, t_end: " << num(kTEnd) << ", rtol: " << num(rtol)
    << ", atol: " << num(1e-2 * rtol) << "}\n"
    << "gravity: [0, 0, " << num(-kG) << "]\n"
    << "nodes:\n"
    << "  - {id: link1, position: [" << num(kA1) << ", 0, 0], mass: " << num(kM1)
    << ", inertia: [0.001, " << num(kJ1) << ", " << num(kJ1) << "]}\n"
    << "  - {id: link2, position: [" << num(kL1 + kA2) << ", 0, 0], mass: " << num(kM2)
    << ", inertia: [0.001, " << num(kJ2) << ", " << num(kJ2) << "]}\n"
    << "joints:\n"
    << "  - {id: shoulder, type: revolute, nodes: [link1, ground], at: [0, 0, 0], "
       "axis: [0, 1, 0]}\n"
    << "  - {id: elbow, type: revolute, nodes: [link2, link1], at: [" << num(kL1)
    << ", 0, 0], axis: [0, 1, 0]}\n"
    << "output: {every: " << num(kEvery) << ", vtk: false}\n";
  return y.str();
}

using State = Eigen::Vector4d;  // alpha1, alpha2, alpha1', alpha2'

/// Lagrange's equations above, solved for the accelerations.
State lagrange_rate(const State& s) {
  const double c = std::cos(s(0) - s(1)), sn = std::sin(s(0) - s(1));
  const double k = kM2 * kL1 * kA2;
  Eigen::Matrix2d m;
  m << kM1 * kA1 * kA1 + kJ1 + kM2 * kL1 * kL1, k * c, k * c, kM2 * kA2 * kA2 + kJ2;
  const Eigen::Vector2d rhs(-k * sn * s(3) * s(3) + (kM1 * kA1 + kM2 * kL1) * kG * std::cos(s(0)),
                            k * sn * s(2) * s(2) + kM2 * kA2 * kG * std::cos(s(1)));
  const Eigen::Vector2d acc = m.partialPivLu().solve(rhs);
  return State(s(2), s(3), acc(0), acc(1));
}

/// The angles at t = 0, every, 2 every, ... up to `until`, by classical RK4 with `steps` steps
/// per output interval.
std::vector<State> rk4_history(int steps, double until) {
  const double h = kEvery / steps;
  State s = State::Zero();
  std::vector<State> out{s};
  const int outputs = static_cast<int>(std::lround(until / kEvery));
  for (int k = 0; k < outputs; ++k) {
    for (int i = 0; i < steps; ++i) s = dynamics_verification::rk4_step(lagrange_rate, s, h);
    out.push_back(s);
  }
  return out;
}

Vec3 direction(double alpha) {
  return Vec3(std::cos(alpha), 0.0, -std::sin(alpha));
}

/// energy.csv's total (0 at t = 0) over the potential energy released from horizontal to hanging,
/// m1 g a1 + m2 g (l1 + a2): its largest magnitude over the outputs and its value at the end.
struct EnergyDrift {
  double largest = 0.0, last = 0.0;
};

EnergyDrift energy_drift(const ProgramRun& run) {
  const double scale = kM1 * kG * kA1 + kM2 * kG * (kL1 + kA2);
  const auto total = read_table(run.out / "energy.csv").values("total");
  EnergyDrift d;
  for (double e : total) d.largest = std::max(d.largest, std::abs(e) / scale);
  if (!total.empty()) d.last = std::abs(total.back()) / scale;
  return d;
}

TEST(JointsDoublePendulum, MatchesLagrangesEquationsAndKeepsEnergyAndJoints) {
  const JointRun fine = run_and_read(double_pendulum_yaml(kRtol), "joints_double_pendulum");
  const ProgramRun& run = fine.run;
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const ProgramRun coarse_run =
      run_yaml(double_pendulum_yaml(kCoarseRtol), "joints_double_pendulum_coarse");
  ASSERT_EQ(coarse_run.exit_code, 0) << coarse_run.stderr_text;
  const Table &nodes = fine.nodes, &joints = fine.joints;
  const auto t = joints.values("time", "shoulder");
  const auto q1 = joints.values("q", "shoulder"), q2 = joints.values("q", "elbow");
  const auto x1 = nodes.values("x", "link1"), y1 = nodes.values("y", "link1"),
             z1 = nodes.values("z", "link1");
  const auto x2 = nodes.values("x", "link2"), y2 = nodes.values("y", "link2"),
             z2 = nodes.values("z", "link2");
  ASSERT_EQ(q2.size(), t.size());
  ASSERT_EQ(x2.size(), t.size());

  // RK4 at h = 1e-4 (100 steps per output); its own error from the run at 2h, whose error is
  // 16 times as large
  const std::vector<State> ref = rk4_history(100, kCompareUntil);
  const std::vector<State> coarse = rk4_history(50, kCompareUntil);
  ASSERT_LE(ref.size(), t.size());
  double angle_error = 0.0, centre_error = 0.0, reference_error = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ASSERT_NEAR(t[k], k * kEvery, 1e-12);
    const double alpha1 = ref[k](0), alpha2 = ref[k](1);
    angle_error =
        std::max({angle_error, std::abs(q1[k] - alpha1), std::abs(q1[k] + q2[k] - alpha2)});
    const Vec3 c1 = kA1 * direction(alpha1), c2 = kL1 * direction(alpha1) + kA2 * direction(alpha2);
    centre_error = std::max({centre_error, (Vec3(x1[k], y1[k], z1[k]) - c1).norm(),
                             (Vec3(x2[k], y2[k], z2[k]) - c2).norm()});
    reference_error =
        std::max(reference_error, (ref[k] - coarse[k]).head<2>().cwiseAbs().maxCoeff());
  }
  // energy over the whole run
  const EnergyDrift drift = energy_drift(run), coarse_drift = energy_drift(coarse_run);
  const double steps = summary_number(run, "steps");
  double turned = 0.0;
  for (double q : q2) turned = std::max(turned, std::abs(q));
  const double violation = largest_violation(run);
  std::printf(
      "[measured] double pendulum, rtol %g: t <= %g against RK4: angles %.1e rad, centres %.1e "
      "(RK4 h vs 2h %.1e); to t = %g: energy total at most %.1e of the released potential "
      "energy, %.1e at the end (steps x rtol %.1e; rtol %g: %.1e, %.1e), largest elbow angle "
      "%.1f rad, constraint violation %.1e; %.2f s\n",
      kRtol, kCompareUntil, angle_error, centre_error, reference_error, kTEnd, drift.largest,
      drift.last, steps * kRtol, kCoarseRtol, coarse_drift.largest, coarse_drift.last, turned,
      violation, run.seconds);
  // the reference is converged far below the comparison
  constexpr double kReferenceConverged = 1e-11;
  EXPECT_LT(reference_error, kReferenceConverged);
  // The same equations: by t = 1 the difference is flexdyn's integration error, rtol 1e-12
  // times the growth of errors in the first second (chaotic, but not yet amplified a
  // hundredfold; measured 4e-11 to 7e-11 on two builds). 1e-9 rad (and 1e-9 on lengths of 1)
  // sees a wrong inertia term or joint arm at the relative level 1e-9.
  constexpr double kEarlyAgreement = 1e-9;
  EXPECT_LT(angle_error, kEarlyAgreement);
  EXPECT_LT(centre_error, kEarlyAgreement);
  // the run is chaotic: the elbow turns over
  EXPECT_GT(turned, M_PI);
  // Ideal joints do no work: the energy error is an integration error. At the end of the run it
  // is within the sum of the local errors, steps x rtol, and it falls with rtol (by about 100
  // from rtol 1e-10; 10 allows scatter), which a joint doing work would not. Its largest value
  // comes where the elbow whips over (t = 5.8, the kinetic energy at its largest): outputs are
  // read from the integrator's interpolant between steps, less accurate than the steps there,
  // and which output catches the peak varies; 1e-8 of the energy scale holds it (measured 1e-9
  // to 2.5e-9 on two builds).
  EXPECT_LT(drift.last, steps * kRtol);
  constexpr double kMinimumDecrease = 10.0;
  EXPECT_LT(drift.last * kMinimumDecrease, coarse_drift.last);
  constexpr double kEnergyTolerance = 1e-8;
  EXPECT_LT(drift.largest, kEnergyTolerance);
  // projection after every step: round-off of coordinates of size 1
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(violation, kRoundOff);
}

}  // namespace
}  // namespace flexdyn::joints_verification
