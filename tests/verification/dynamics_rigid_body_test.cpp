// Torque-free asymmetric rigid body (REFERENCE.md section 4, grade A): a single node with
// mass and principal inertia (1, 2, 3), no load, spinning near its intermediate axis.
// Checks: kinetic energy and global angular momentum R I omega conserved; the intermediate-axis
// spin flips (omega2 changes sign) and the orientation passes every angle (Rodrigues re-basing);
// Rodrigues and Euler parameters agree; and omega(t), R(t) agree with an independent
// fixed-step RK4 integration of Euler's equations and quaternion kinematics written here.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

const Vec3 kInertia(1.0, 2.0, 3.0);
// Spin about the intermediate axis b2 with a perturbation of 10 % about b1 and b3: the spin
// flips about every 11 time units (9 flips in t_end = 100).
const Vec3 kOmega0(0.1, 1.0, 0.1);
constexpr double kTEnd = 100.0;
constexpr double kEvery = 0.05;

std::string body_yaml(const std::string& parameters, double rtol, double atol, double t_end) {
  std::ostringstream y;
  y << "title: torque-free asymmetric rigid body\n"
    << "analysis: {type: dynamic, t_end: " << num(t_end) << ", rtol: " << num(rtol)
    << ", atol: " << num(atol) << "}\n"
    << "rotations: {parameters: " << parameters << "}\n"
    << "nodes:\n"
    << "  - {id: body, position: [0, 0, 0], mass: 1, inertia: " << vec(kInertia)
    << ", angular_velocity: " << vec(kOmega0) << "}\n"
    << "output: {every: " << num(kEvery) << ", vtk: false}\n";
  return y.str();
}

// -------------------------------------------------------------------------------------------
// The independent integration: Euler's equations I w' = (I w) x w (body axes) and quaternion
// kinematics q' = q (0, w) / 2 (q maps body to global), classical RK4 at a fixed step.

using RigidState = Eigen::Matrix<double, 7, 1>;  // w (3), q = (w, x, y, z)

RigidState rigid_rate(const RigidState& s) {
  const Vec3 w = s.head<3>();
  const Vec3 h = kInertia.cwiseProduct(w);
  RigidState d;
  d.head<3>() = h.cross(w).cwiseQuotient(kInertia);
  const Eigen::Quaterniond q(s(3), s(4), s(5), s(6));
  const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  d(3) = 0.5 * qd.w();
  d.segment<3>(4) = 0.5 * qd.vec();
  return d;
}

/// States at t = k * every for k = 0 .. t_end / every, RK4 with `substeps` steps per interval.
std::vector<RigidState> rk4_reference(double t_end, double every, int substeps) {
  RigidState s;
  s << kOmega0, 1.0, 0.0, 0.0, 0.0;
  const double h = every / substeps;
  const long outputs = std::lround(t_end / every);
  std::vector<RigidState> out{s};
  for (long k = 0; k < outputs; ++k) {
    for (int i = 0; i < substeps; ++i) s = rk4_step(rigid_rate, s, h);
    s.tail<4>().normalize();
    out.push_back(s);
  }
  return out;
}

Mat3 rotation_of(const RigidState& s) {
  return rotation_of_q(s.tail<4>());
}

double kinetic(const Vec3& w) {
  return 0.5 * w.dot(kInertia.cwiseProduct(w));
}
Vec3 momentum(const Mat3& r, const Vec3& w) {
  return r * kInertia.cwiseProduct(w);
}

struct Invariants {
  double energy = 0.0, momentum = 0.0, min_q0 = 1.0;  // largest relative drifts; min |q0|
  int flips = 0;                                      // sign changes of omega2
  long steps = 0, rebases = 0;
};

Invariants invariants(double rtol) {
  const DynamicRun run =
      integrate_yaml(body_yaml("rodrigues", rtol, 1e-4 * rtol, kTEnd), "body.yaml");
  EXPECT_TRUE(run.report.ok) << run.report.message;
  Invariants out;
  out.steps = run.report.steps;
  out.rebases = run.report.rebases;
  const int b = run.node("body");
  const double k0 = kinetic(kOmega0);
  const Vec3 h0 = momentum(Mat3::Identity(), kOmega0);
  for (std::size_t k = 0; k < run.size(); ++k) {
    const Vec3 w = run.omega(k, b);
    out.energy = std::max(out.energy, std::abs(run.energy(k).kinetic - k0) / k0);
    out.momentum =
        std::max(out.momentum, (momentum(run.rotation(k, b), w) - h0).norm() / h0.norm());
    out.min_q0 = std::min(out.min_q0, std::abs(run.at(k, b).q(0)));
    if (k > 0 && (run.omega(k - 1, b).y() < 0) != (w.y() < 0)) ++out.flips;
  }
  return out;
}

TEST(DynamicsRigidBody, ConservesEnergyAndMomentumThroughFlips) {
  constexpr double kRtol = 1e-10;
  const Invariants a = invariants(kRtol);
  const Invariants b = invariants(kRtol / 10);
  int rk4_flips = 0;
  const auto reference = rk4_reference(kTEnd, kEvery, 50);
  for (std::size_t k = 1; k < reference.size(); ++k)
    if ((reference[k - 1](1) < 0) != (reference[k](1) < 0)) ++rk4_flips;
  // A priori bound: the error test holds each step's local error below rtol (relative; the
  // state is of order 1), and the invariants are not amplified by the flips, so they drift at
  // most by the sum of the local errors, steps x rtol (the classical global bound of
  // error-per-step control).
  const double kInvariantTolerance = static_cast<double>(a.steps) * kRtol;
  // Conservation belongs to the equations, not to the tolerance: the drift must fall with
  // rtol (tolerance proportionality gives ~10 per decade; 3 allows pre-asymptotic scatter).
  constexpr double kMinimumDecrease = 3.0;
  std::printf(
      "[measured] rigid body, rtol %g: %ld steps, %ld rebases, %d flips (RK4 %d), energy "
      "drift %.2e, momentum drift %.2e (bound %.2e), min |q0| %.2e; rtol %g: energy "
      "%.2e, momentum %.2e\n",
      kRtol, a.steps, a.rebases, a.flips, rk4_flips, a.energy, a.momentum, kInvariantTolerance,
      a.min_q0, kRtol / 10, b.energy, b.momentum);
  EXPECT_LT(a.energy, kInvariantTolerance);
  EXPECT_LT(a.momentum, kInvariantTolerance);
  EXPECT_LT(b.energy * kMinimumDecrease, a.energy);
  EXPECT_LT(b.momentum * kMinimumDecrease, a.momentum);
  // Tennis-racket effect: omega2 changes sign at every flip, as often as in the independent
  // RK4 integration (9 times in t_end = 100).
  EXPECT_GE(a.flips, 4);
  EXPECT_EQ(a.flips, rk4_flips);
  // The orientation passes every angle: through 180 degrees (|q0| = cos(angle/2) near 0) and
  // the Rodrigues vector is re-based on the way (at 135 degrees).
  EXPECT_LT(a.min_q0, 0.05);
  EXPECT_GT(a.rebases, 0);
}

/// Largest difference of omega and of the rotation between two runs with the same outputs,
/// over the outputs with t <= t_max.
std::pair<double, double> difference(const DynamicRun& a, const DynamicRun& b,
                                     double t_max = 1e300) {
  double dw = 0.0, dr = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()) && a.time(k) <= t_max; ++k) {
    dw = std::max(dw, (a.omega(k, 0) - b.omega(k, 0)).norm());
    dr = std::max(dr, rotation_distance(a.rotation(k, 0), b.rotation(k, 0)));
  }
  return {dw, dr};
}

TEST(DynamicsRigidBody, RodriguesAndEulerParametersAgree) {
  constexpr double kRtol = 1e-10;
  constexpr double kAtol = 1e-14;
  const DynamicRun rod = integrate_yaml(body_yaml("rodrigues", kRtol, kAtol, kTEnd), "rod.yaml");
  const DynamicRun eul = integrate_yaml(body_yaml("euler", kRtol, kAtol, kTEnd), "eul.yaml");
  // the same at rtol / 10: by tolerance proportionality (global error ~ rtol) the difference
  // estimates each run's own global error
  const DynamicRun rod10 =
      integrate_yaml(body_yaml("rodrigues", kRtol / 10, kAtol / 10, kTEnd), "rod10.yaml");
  const DynamicRun eul10 =
      integrate_yaml(body_yaml("euler", kRtol / 10, kAtol / 10, kTEnd), "eul10.yaml");
  ASSERT_TRUE(rod.report.ok && eul.report.ok && rod10.report.ok && eul10.report.ok);
  ASSERT_EQ(rod.size(), eul.size());
  // Near the separatrix a small error in the invariants changes the flip period, so the
  // trajectory error grows about linearly with the number of flips; the two parametrizations
  // differ only by their integration errors. Over the first three flips (t <= 33) the
  // stated level holds: rtol 1e-10 gives agreement to 1e-6 (MODEL_FORMAT.md: same answer).
  constexpr double kThreeFlips = 33.0;
  constexpr double kAgreement = 1e-6;
  const auto [dw3, dr3] = difference(rod, eul, kThreeFlips);
  const auto [dw, dr] = difference(rod, eul);
  const auto [ew_rod, er_rod] = difference(rod, rod10);
  const auto [ew_eul, er_eul] = difference(eul, eul10);
  std::printf(
      "[measured] rodrigues vs euler, rtol %g: 3 flips omega %.2e rotation %.2e; "
      "t <= %g omega %.2e rotation %.2e; own error estimates rodrigues %.2e %.2e, euler "
      "%.2e %.2e; rebases %ld\n",
      kRtol, dw3, dr3, kTEnd, dw, dr, ew_rod, er_rod, ew_eul, er_eul, rod.report.rebases);
  EXPECT_LT(dw3, kAgreement);
  EXPECT_LT(dr3, kAgreement);
  // over the whole run: within twice the sum of the estimated errors (the estimate from one
  // decade of rtol falls short by the ratio e(rtol / 10) / e(rtol), about 0.2 here)
  constexpr double kEstimateSafety = 2.0;
  EXPECT_LT(dw, kEstimateSafety * (ew_rod + ew_eul));
  EXPECT_LT(dr, kEstimateSafety * (er_rod + er_eul));
}

// `switching`, the paper's section 6 literally: the total Rodrigues vector of the body, switched
// to Euler parameters beyond 120 degrees and back below 90. The body turns about 16 times in
// t_end = 100 (|omega| ~ 1), its parameters switch again and again, and the motion is the one
// that re-based Rodrigues vectors and Euler parameters give, within the integration error.
TEST(DynamicsRigidBody, SwitchingParametersAgreeWithTheOtherTwo) {
  constexpr double kRtol = 1e-10;
  constexpr double kAtol = 1e-14;
  const DynamicRun sw = integrate_yaml(body_yaml("switching", kRtol, kAtol, kTEnd), "sw.yaml");
  const DynamicRun sw10 =
      integrate_yaml(body_yaml("switching", kRtol / 10, kAtol / 10, kTEnd), "sw10.yaml");
  const DynamicRun rod = integrate_yaml(body_yaml("rodrigues", kRtol, kAtol, kTEnd), "rod.yaml");
  const DynamicRun rod10 =
      integrate_yaml(body_yaml("rodrigues", kRtol / 10, kAtol / 10, kTEnd), "rod10.yaml");
  const DynamicRun eul = integrate_yaml(body_yaml("euler", kRtol, kAtol, kTEnd), "eul.yaml");
  const DynamicRun eul10 =
      integrate_yaml(body_yaml("euler", kRtol / 10, kAtol / 10, kTEnd), "eul10.yaml");
  ASSERT_TRUE(sw.report.ok && sw10.report.ok && rod.report.ok && eul.report.ok);
  ASSERT_EQ(sw.size(), eul.size());
  // Sampled at the outputs, the rotation angle from the initial orientation goes from below 60
  // to above 157 degrees (|q0| = |cos(theta / 2)| > 0.866, < 0.2) and back: each such
  // transition passes one of the thresholds (90 and 120 degrees), so it implies a switch.
  int transitions = 0;
  int side = 0;  // -1 last seen low, +1 last seen high
  for (std::size_t k = 0; k < sw.size(); ++k) {
    const double q0 = std::abs(sw.at(k, 0).q(0));
    const int now = q0 > 0.866 ? -1 : q0 < 0.2 ? 1 : 0;
    if (now != 0 && side != 0 && now != side) ++transitions;
    if (now != 0) side = now;
  }
  const auto [ew_sw, er_sw] = difference(sw, sw10);
  const auto [ew_rod, er_rod] = difference(rod, rod10);
  const auto [ew_eul, er_eul] = difference(eul, eul10);
  const auto [dw_rod3, dr_rod3] = difference(sw, rod, 33.0);
  const auto [dw_eul3, dr_eul3] = difference(sw, eul, 33.0);
  const auto [dw_rod, dr_rod] = difference(sw, rod);
  const auto [dw_eul, dr_eul] = difference(sw, eul);
  std::printf(
      "[measured] switching, rtol %g: %ld switches, %d transitions near 0 <-> near 180 degrees, "
      "%ld rebases; vs "
      "rodrigues 3 flips %.2e %.2e, all %.2e %.2e; vs euler 3 flips %.2e %.2e, all %.2e %.2e; "
      "own error estimate %.2e %.2e\n",
      kRtol, sw.report.parameter_switches, transitions, sw.report.rebases, dw_rod3, dr_rod3, dw_rod,
      dr_rod, dw_eul3, dr_eul3, dw_eul, dr_eul, ew_sw, er_sw);
  EXPECT_GE(transitions, 10);  // the orientation passes 180 degrees again and again
  EXPECT_GE(sw.report.parameter_switches, transitions);
  EXPECT_EQ(sw.report.rebases, 0);
  // over three flips the stated agreement of MODEL_FORMAT.md (as rodrigues vs euler above)
  constexpr double kAgreement = 1e-6;
  EXPECT_LT(dw_rod3, kAgreement);
  EXPECT_LT(dr_rod3, kAgreement);
  EXPECT_LT(dw_eul3, kAgreement);
  EXPECT_LT(dr_eul3, kAgreement);
  // over the whole run within twice the sum of the estimated errors (see above)
  constexpr double kEstimateSafety = 2.0;
  EXPECT_LT(dw_rod, kEstimateSafety * (ew_sw + ew_rod));
  EXPECT_LT(dr_rod, kEstimateSafety * (er_sw + er_rod));
  EXPECT_LT(dw_eul, kEstimateSafety * (ew_sw + ew_eul));
  EXPECT_LT(dr_eul, kEstimateSafety * (er_sw + er_eul));
}

TEST(DynamicsRigidBody, MatchesIndependentRk4) {
  constexpr double kRtol = 1e-12;
  const DynamicRun run = integrate_yaml(body_yaml("rodrigues", kRtol, 1e-15, kTEnd), "rk.yaml");
  const DynamicRun run10 =
      integrate_yaml(body_yaml("rodrigues", kRtol / 10, 1e-16, kTEnd), "rk10.yaml");
  ASSERT_TRUE(run.report.ok && run10.report.ok);
  // RK4 at h = 1e-3 (error ~ h^4 ~ 1e-12 a step); its own error from the run at 2h: the
  // difference is 15 times the error of the finer run (order 4)
  const auto fine = rk4_reference(kTEnd, kEvery, 50);
  const auto coarse = rk4_reference(kTEnd, kEvery, 25);
  ASSERT_EQ(fine.size(), run.size());
  double dw = 0.0, dr = 0.0, rk_w = 0.0, rk_r = 0.0;
  for (std::size_t k = 0; k < run.size(); ++k) {
    dw = std::max(dw, (run.omega(k, 0) - fine[k].head<3>()).norm());
    dr = std::max(dr, rotation_distance(run.rotation(k, 0), rotation_of(fine[k])));
    rk_w = std::max(rk_w, (coarse[k].head<3>() - fine[k].head<3>()).norm() / 15.0);
    rk_r = std::max(rk_r, rotation_distance(rotation_of(coarse[k]), rotation_of(fine[k])) / 15.0);
  }
  const auto [ew, er] = difference(run, run10);
  std::printf(
      "[measured] flexdyn (rtol %g) vs RK4 h=1e-3 over t <= %g: omega %.2e, rotation "
      "%.2e; flexdyn error estimate %.2e %.2e; RK4 error estimate %.2e %.2e; %.3f s\n",
      kRtol, kTEnd, dw, dr, ew, er, rk_w, rk_r, run.seconds);
  // agreement within twice the sum of both error estimates (see above)
  constexpr double kEstimateSafety = 2.0;
  EXPECT_LT(dw, kEstimateSafety * (ew + rk_w));
  EXPECT_LT(dr, kEstimateSafety * (er + rk_r));
  // and the estimates are small: over 9 flips the error stays below 1e6 rtol
  constexpr double kGlobalErrorBound = 1e6 * kRtol;
  EXPECT_LT(ew, kGlobalErrorBound);
  EXPECT_LT(er, kGlobalErrorBound);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification

namespace flexdyn::dynamics_verification {
namespace {

// Dense output. Every result row is an interpolated state (ARKODE's Hermite interpolant between
// steps), so its accuracy is part of the results'. With fixed steps h (max_step = h, loose
// tolerances, Euler parameters: no restarts) and output times that fall inside steps
// (every 0.073 against h = 0.2 ... 0.025), the output error against the RK4 reference (h = 1e-3,
// aligned with the outputs: 73 steps each) must fall at the order of the method: interpolation of
// degree 5 from values and derivatives at the step ends has an error O(h^6) when they are
// exact, O(h e_f) when the end-point derivative carries an error e_f. The slope must lie in
// [4, 7.5] as for the steps themselves (dynamics_integrator_order_test.cpp).
std::string fixed_step_body_yaml(double h) {
  std::ostringstream y;
  y << "title: torque-free rigid body, dense output\n"
    << "analysis: {type: dynamic, t_end: 2.19, rtol: 0.1, atol: 0.1, max_step: " << num(h) << "}\n"
    << "rotations: {parameters: euler}\n"
    << "nodes:\n"
    << "  - {id: body, position: [0, 0, 0], mass: 1, inertia: " << vec(kInertia)
    << ", angular_velocity: " << vec(kOmega0) << "}\n"
    << "output: {every: 0.073, vtk: false}\n";
  return y.str();
}

TEST(DynamicsRigidBody, DenseOutputKeepsTheOrder) {
  constexpr double kEveryOut = 0.073, kTEndOut = 2.19;
  const auto reference = rk4_reference(kTEndOut, kEveryOut, 73);
  std::vector<double> log_h, log_e;
  std::printf("[measured] dense output, fixed steps:");
  for (double h : {0.2, 0.1, 0.05, 0.025}) {
    const DynamicRun run = integrate_yaml(fixed_step_body_yaml(h), "dense.yaml");
    ASSERT_TRUE(run.report.ok);
    ASSERT_EQ(run.size(), reference.size());
    double e = 0.0;  // at the interior outputs (the last one is a step end: the stop time)
    for (std::size_t k = 1; k + 1 < run.size(); ++k)
      e = std::max(e, (run.omega(k, 0) - reference[k].head<3>()).norm() +
                          rotation_distance(run.rotation(k, 0), rotation_of(reference[k])));
    const double e_end = (run.omega(run.size() - 1, 0) - reference.back().head<3>()).norm();
    log_h.push_back(std::log(h));
    log_e.push_back(std::log(e));
    std::printf(" h %g: outputs %.2e (step end %.2e);", h, e, e_end);
  }
  const double p = slope(log_h, log_e);
  std::printf(" slope %.2f\n", p);
  constexpr double kSlopeLow = 4.0, kSlopeHigh = 7.5;
  EXPECT_GT(p, kSlopeLow);
  EXPECT_LT(p, kSlopeHigh);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
